# Reuses tests/nn_noalloc's counting allocator (glibc entry points replaced, forwarding to __libc_*).
rlrepro_gtest(ppo_noalloc LIBS rlrepro_algos LABELS unit TIMEOUT 120)
target_sources(test_ppo_noalloc PRIVATE ${CMAKE_SOURCE_DIR}/tests/nn_noalloc/counting_allocator.cpp)
