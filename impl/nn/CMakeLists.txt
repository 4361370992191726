rlrepro_module(nn DEPS rlrepro_core)
