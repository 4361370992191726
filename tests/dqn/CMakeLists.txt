# The allocation counter (tests/support) replaces malloc for this binary; it only counts while
# switched on, so the other tests are unaffected.
rlrepro_gtest(dqn LIBS rlrepro_algos rlrepro_train LABELS unit TIMEOUT 120)
target_link_libraries(test_dqn PRIVATE rlrepro_heap_counter)
