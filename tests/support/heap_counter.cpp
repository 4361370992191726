#include "tests/support/heap_counter.hpp"

#include <atomic>
#include <cstddef>

// glibc exports its allocator under these names; the replacements below forward to them, which
// glibc documents as a valid way to interpose malloc ("Replacing malloc", glibc manual 3.2.5).
extern "C" {
void* __libc_malloc(size_t n);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t n);
void* __libc_memalign(size_t alignment, size_t n);
void __libc_free(void* p);
}

namespace {
std::atomic<int> g_active{0};
std::atomic<int64_t> g_allocations{0};
inline void note() {
  if (g_active.load(std::memory_order_relaxed) > 0) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(size_t alignment, size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
  note();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}

namespace rlrepro::testing {

// Counting starts at zero for each counter; nesting is not needed by the tests.
HeapCounter::HeapCounter() { start_counting_allocations(); }
HeapCounter::~HeapCounter() { g_active.fetch_sub(1); }
int64_t HeapCounter::allocations() const { return g_allocations.load(); }

void start_counting_allocations() {
  g_allocations.store(0);
  g_active.fetch_add(1);
}

long stop_counting_allocations() {
  g_active.fetch_sub(1);
  return static_cast<long>(g_allocations.load());
}

}  // namespace rlrepro::testing
