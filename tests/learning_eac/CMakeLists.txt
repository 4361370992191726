rlrepro_gtest(learning_eac LIBS rlrepro_algos LABELS learning TIMEOUT 1800)
