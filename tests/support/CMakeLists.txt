# Test support shared by several test binaries. The heap counter replaces the C allocator, so only
# binaries that count allocations link it.
add_library(rlrepro_heap_counter OBJECT heap_counter.cpp)
target_link_libraries(rlrepro_heap_counter PUBLIC rlrepro_flags)
