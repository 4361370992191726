rlrepro_gtest(sac LIBS rlrepro_algos rlrepro_train)
