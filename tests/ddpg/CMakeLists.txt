# DDPG-specific tests (one critic, the action at the critic's second layer, weight decay, OU noise)
# and the allocation count of DDPG/TD3 updates: this binary replaces the C allocator with
# tests/support's counting one (it only counts; the other tests here are unaffected).
rlrepro_gtest(ddpg LIBS rlrepro_algos)
target_link_libraries(test_ddpg PRIVATE rlrepro_heap_counter)
target_include_directories(test_ddpg PRIVATE ${CMAKE_SOURCE_DIR}/tests/td3)
