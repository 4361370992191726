#include "core/cpu_cache.hpp"

#include <algorithm>

#include <malloc.h>
#include <unistd.h>

#include <Eigen/Core>

#include "core/error.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace rlrepro {
namespace {

// No real CPU gives one core more than this much L3 (the largest today, 3D V-Cache parts, give
// 12 MiB per core); a larger "share" means the reported size or the sharing count is wrong.
constexpr long kMaxL3PerCore = 16L * 1024 * 1024;

// Number of logical processors sharing the L3, from the deterministic cache-parameter leaf
// (Intel leaf 4, AMD leaf 0x8000001D when TOPOEXT is present); 0 when the CPU or hypervisor
// does not say.
long l3_sharing_count() {
#if defined(__x86_64__) || defined(__i386__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(0, &a, &b, &c, &d)) return 0;
  const bool amd = b == 0x68747541;  // "Auth"enticAMD
  unsigned leaf = 4;
  if (amd) {
    unsigned ext_max = __get_cpuid_max(0x80000000, nullptr);
    if (ext_max < 0x8000001D) return 0;
    __cpuid(0x80000001, a, b, c, d);
    if (!(c & (1u << 22))) return 0;  // no TOPOEXT: leaf 0x8000001D is not defined
    leaf = 0x8000001D;
  } else if (a < 4) {
    return 0;
  }
  for (unsigned sub = 0; sub < 16; ++sub) {
    __cpuid_count(leaf, sub, a, b, c, d);
    const unsigned type = a & 31u;
    if (type == 0) break;
    const unsigned level = (a >> 5) & 7u;
    if (level == 3 && (type == 1 || type == 3)) return long((a >> 14) & 0xFFFu) + 1;
  }
#endif
  return 0;
}

CacheConfig compute_and_apply() {
  CacheConfig cfg;
  cfg.l1 = long(Eigen::l1CacheSize());
  cfg.l2 = long(Eigen::l2CacheSize());
  cfg.l3_detected = long(Eigen::l3CacheSize());
  const long online = std::max(1L, long(sysconf(_SC_NPROCESSORS_ONLN)));
  cfg.l3_used = per_core_l3_share(cfg.l3_detected, l3_sharing_count(), online, cfg.l2, &cfg.reason);
  Eigen::setCpuCacheSizes(cfg.l1, cfg.l2, cfg.l3_used);

  // Keep freed GEMM packing buffers in the heap instead of returning them to the kernel on every
  // free (see the header). Setting either threshold disables glibc's dynamic adjustment, so both
  // are set: blocks under 32 MiB come from the heap, and up to 64 MiB of free top stays mapped.
  constexpr int kMmapThreshold = 32 * 1024 * 1024, kTrimThreshold = 64 * 1024 * 1024;
  cfg.heap_trim_raised = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 && mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  cfg.reason += cfg.heap_trim_raised ? "; glibc mmap/trim thresholds raised to 32/64 MiB"
                                     : "; glibc mallopt refused, heap thresholds unchanged";
  return cfg;
}

}  // namespace

long per_core_l3_share(long l3_detected, long sharing_count, long online_cpus, long l2, std::string* reason) {
  std::string why;
  long share = 0;
  if (l3_detected <= 0) {
    share = 0;  // Eigen then treats the machine as having no L3, which is what it has
    why = "no L3 reported";
  } else if (sharing_count > 0) {
    share = l3_detected / sharing_count;
    why = cat("L3 ", l3_detected, " B shared by ", sharing_count, " logical processors (CPUID)");
  } else {
    // The cache leaf is absent (typical under hypervisors): assume every online processor shares
    // it, which can only overestimate the share of a processor in a sliced host.
    share = l3_detected / std::max(1L, online_cpus);
    why = cat("L3 ", l3_detected, " B, sharing count unknown, divided by ", online_cpus, " online CPUs");
  }
  if (share > kMaxL3PerCore) {
    share = kMaxL3PerCore;
    why += cat(", capped at ", kMaxL3PerCore, " B per core (no CPU has more; the report is implausible)");
  }
  if (share > 0 && share < l2) {
    share = l2;  // Eigen's blocking assumes l3 >= l2
    why += ", raised to L2";
  }
  if (reason) *reason = why;
  return share;
}

CacheConfig configure_eigen_caches() {
  static const CacheConfig config = compute_and_apply();
  return config;
}

}  // namespace rlrepro
