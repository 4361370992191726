rlrepro_module(stats DEPS rlrepro_core Boost::boost)
