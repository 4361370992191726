# The allocation counter of tests/nn_noalloc replaces malloc for this binary; it only counts while
# switched on, so the other tests are unaffected.
rlrepro_gtest(dqn LIBS rlrepro_algos rlrepro_train LABELS unit TIMEOUT 120)
target_sources(test_dqn PRIVATE ${CMAKE_SOURCE_DIR}/tests/nn_noalloc/counting_allocator.cpp)
