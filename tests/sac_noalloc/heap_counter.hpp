#pragma once
// Counts heap allocations made by this process while a HeapCounter is alive. The test binary
// replaces glibc's malloc family (heap_counter.cpp) with thin forwarders that count, so every
// allocation is seen: operator new, Eigen's aligned_malloc, std::string, all end in malloc.
#include <cstdint>

namespace rlrepro::testing {

class HeapCounter {
 public:
  HeapCounter();
  ~HeapCounter();
  HeapCounter(const HeapCounter&) = delete;
  HeapCounter& operator=(const HeapCounter&) = delete;
  int64_t allocations() const;  // since construction
};

}  // namespace rlrepro::testing
