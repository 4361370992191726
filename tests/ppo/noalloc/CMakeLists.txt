# Links the shared counting allocator (tests/support) (glibc entry points replaced, forwarding to __libc_*).
rlrepro_gtest(ppo_noalloc LIBS rlrepro_algos LABELS unit TIMEOUT 120)
target_link_libraries(test_ppo_noalloc PRIVATE rlrepro_heap_counter)
