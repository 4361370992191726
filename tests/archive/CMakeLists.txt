rlrepro_gtest(archive LIBS rlrepro_core)
