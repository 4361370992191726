rlrepro_gtest(eac LIBS rlrepro_algos rlrepro_train)
