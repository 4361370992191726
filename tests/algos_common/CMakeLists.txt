rlrepro_gtest(algos_common LIBS rlrepro_algos)
