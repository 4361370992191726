#pragma once
// Heap-allocation counter of the nn_noalloc test binary (see counting_allocator.cpp).
namespace rlrepro::testing {
void start_counting_allocations();
long stop_counting_allocations();  // allocations since start
}  // namespace rlrepro::testing
