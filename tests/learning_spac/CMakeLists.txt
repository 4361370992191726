rlrepro_gtest(learning_spac LIBS rlrepro_train rlrepro_algos rlrepro_envs LABELS learning TIMEOUT 1200)
