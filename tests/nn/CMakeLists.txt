rlrepro_gtest(nn LIBS rlrepro_nn LABELS unit TIMEOUT 120)
