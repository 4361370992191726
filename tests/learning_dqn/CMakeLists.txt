rlrepro_gtest(learning_dqn LIBS rlrepro_algos rlrepro_train LABELS learning TIMEOUT 900)
