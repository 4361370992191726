rlrepro_gtest(core LIBS rlrepro_core rlrepro_envs)
