rlrepro_gtest(learning_sac LIBS rlrepro_train LABELS learning TIMEOUT 600)
