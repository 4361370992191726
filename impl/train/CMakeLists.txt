rlrepro_module(train DEPS rlrepro_core rlrepro_envs rlrepro_algos)
