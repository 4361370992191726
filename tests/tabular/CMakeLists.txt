rlrepro_gtest(tabular LIBS rlrepro_tabular)
