rlrepro_gtest(sac_noalloc LIBS rlrepro_algos)
