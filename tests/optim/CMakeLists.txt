rlrepro_gtest(optim LIBS rlrepro_optim)
