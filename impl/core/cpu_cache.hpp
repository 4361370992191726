#pragma once
// Eigen's GEMM blocking from sane cache sizes, and a heap that does not thrash when GEMM packing
// buffers outgrow the stack.
//
// What was measured on the project's VMs (AMD EPYC under a hypervisor, Eigen 3.4.0): CPUID reports
// L1d 48 KiB, L2 1 MiB (right) and an L3 of 508 MiB (532676608 B; the hypervisor's leaf 0x80000006),
// and neither leaf 4 nor 0x8000001D says how many cores share it. In Eigen 3.4 the single-threaded
// blocking heuristic does not read the L3 size at all beyond "is it non-zero" (it assumes a fixed
// 1.5 MB per core); only the multi-threaded path divides L3 between threads. What actually made a
// 256^3 float GEMM run at ~25-35 GFLOP/s instead of ~150 is the heap: its two packing buffers are
// 256 KiB each, above Eigen's default stack limit (128 KiB), so every product mallocs and frees them,
// and glibc's default trim threshold hands the top of the heap back to the kernel (brk) on every
// free, so every product page-faults its buffers in again (measured: 4000 brk calls and 40% system
// time in 1.5 s). The project compiles with EIGEN_STACK_ALLOCATION_LIMIT=1 MiB, which avoids this
// up to 1 MiB blocks; configure_eigen_caches() also raises glibc's trim/mmap thresholds so larger
// products do not thrash either, and gives Eigen the per-core share of L3 (right for the
// multi-threaded path, harmless for the single-threaded one).
#include <string>

namespace rlrepro {

struct CacheConfig {
  long l1 = 0;           // bytes, as Eigen detected (CPUID)
  long l2 = 0;
  long l3_detected = 0;  // whole L3 as CPUID reports it
  long l3_used = 0;      // what Eigen is told: the per-core share, bounded
  std::string reason;    // how l3_used was derived, and what was done to the heap
  bool heap_trim_raised = false;  // glibc trim/mmap thresholds were raised (see above)
};

// Idempotent and thread-safe: the first call configures Eigen and glibc; later calls return the
// same result. Call at the start of main() and of every benchmark or test that times GEMMs.
CacheConfig configure_eigen_caches();

// The pure rule behind l3_used, exposed for tests: the L3 share of one core given the detected
// size, how many logical processors share it (0 = unknown) and how many are online.
long per_core_l3_share(long l3_detected, long sharing_count, long online_cpus, long l2, std::string* reason);

}  // namespace rlrepro
