rlrepro_gtest(replay LIBS rlrepro_replay)
