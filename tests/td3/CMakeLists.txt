rlrepro_gtest(td3 LIBS rlrepro_algos)
