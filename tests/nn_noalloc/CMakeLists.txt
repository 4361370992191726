# Its own binary because it replaces the C allocator (malloc & co.) to count heap allocations.
rlrepro_gtest(nn_noalloc LIBS rlrepro_nn rlrepro_heap_counter LABELS unit TIMEOUT 120)
