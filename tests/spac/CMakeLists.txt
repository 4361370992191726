rlrepro_gtest(spac LIBS rlrepro_algos rlrepro_envs)
