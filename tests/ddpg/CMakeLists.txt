# DDPG-specific tests (one critic, the action at the critic's second layer, weight decay, OU noise)
# and the allocation count of DDPG/TD3 updates: this binary replaces the C allocator with
# nn_noalloc's counting one (it only counts; the other tests here are unaffected).
rlrepro_gtest(ddpg LIBS rlrepro_algos)
target_sources(test_ddpg PRIVATE ${CMAKE_SOURCE_DIR}/tests/nn_noalloc/counting_allocator.cpp)
target_include_directories(test_ddpg PRIVATE ${CMAKE_SOURCE_DIR}/tests/td3)
