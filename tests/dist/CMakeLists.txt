rlrepro_gtest(dist LIBS rlrepro_dist Boost::headers LABELS unit)
