rlrepro_gtest(learning_sac LIBS rlrepro_algos LABELS learning TIMEOUT 600)
