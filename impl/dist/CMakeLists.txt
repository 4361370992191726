rlrepro_module(dist DEPS rlrepro_core)
