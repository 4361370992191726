rlrepro_module(optim DEPS rlrepro_core)
