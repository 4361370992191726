rlrepro_gtest(learning_eac LIBS rlrepro_train LABELS learning TIMEOUT 1800)
