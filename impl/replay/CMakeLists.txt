rlrepro_module(replay DEPS rlrepro_core)
