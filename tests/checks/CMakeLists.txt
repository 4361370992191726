rlrepro_gtest(checks LIBS rlrepro_checks)
