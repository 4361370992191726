// The per-core L3 rule and the idempotence of configure_eigen_caches().
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "core/cpu_cache.hpp"

namespace rlrepro {
namespace {

constexpr long MiB = 1024 * 1024;

TEST(CpuCache, PerCoreShareRule) {
  std::string why;
  // Known sharing count: a plain division (32 MiB over 16 threads).
  EXPECT_EQ(per_core_l3_share(32 * MiB, 16, 2, MiB, &why), 2 * MiB);
  // Unknown sharing count: divide by online CPUs; 508 MiB over 2 is implausible and capped.
  EXPECT_EQ(per_core_l3_share(508 * MiB, 0, 2, MiB, &why), 16 * MiB);
  EXPECT_NE(why.find("capped"), std::string::npos) << why;
  // Never below L2, and 0 (no L3) stays 0.
  EXPECT_EQ(per_core_l3_share(8 * MiB, 64, 64, MiB, &why), MiB);
  EXPECT_EQ(per_core_l3_share(0, 0, 4, MiB, &why), 0);
}

TEST(CpuCache, ConfigureIsIdempotentAndTellsEigen) {
  const CacheConfig a = configure_eigen_caches();
  const CacheConfig b = configure_eigen_caches();
  EXPECT_EQ(a.l3_used, b.l3_used);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(long(Eigen::l3CacheSize()), a.l3_used);
  EXPECT_EQ(long(Eigen::l1CacheSize()), a.l1);
  EXPECT_LE(a.l3_used, 16 * MiB);
  EXPECT_FALSE(a.reason.empty());
}

}  // namespace
}  // namespace rlrepro
