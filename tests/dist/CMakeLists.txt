rlrepro_gtest(dist LIBS rlrepro_dist Boost::headers rlrepro_heap_counter LABELS unit)
