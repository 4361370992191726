rlrepro_gtest(learning_ppo LIBS rlrepro_algos rlrepro_train rlrepro_envs LABELS learning TIMEOUT 900)
