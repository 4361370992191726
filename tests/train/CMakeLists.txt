rlrepro_gtest(train LIBS rlrepro_train)
