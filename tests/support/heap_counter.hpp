#pragma once
// Counts heap allocations made by this process. A test binary that links rlrepro_heap_counter
// replaces glibc's malloc family with thin forwarders that count, so every allocation is seen:
// operator new, Eigen's aligned_malloc and std containers all end in malloc. Counting is off
// except inside a HeapCounter's lifetime (or between start/stop), so the rest of the binary runs
// as usual.
#include <cstdint>

namespace rlrepro::testing {

class HeapCounter {
 public:
  HeapCounter();  // resets the count to zero and starts counting
  ~HeapCounter();
  HeapCounter(const HeapCounter&) = delete;
  HeapCounter& operator=(const HeapCounter&) = delete;
  int64_t allocations() const;  // since construction
};

void start_counting_allocations();
long stop_counting_allocations();  // allocations since start

}  // namespace rlrepro::testing
