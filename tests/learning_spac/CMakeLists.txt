rlrepro_gtest(learning_spac LIBS rlrepro_train LABELS learning TIMEOUT 1200)
