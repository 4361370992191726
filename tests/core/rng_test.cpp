#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rlrepro {
namespace {

std::vector<uint64_t> draws(Rng r, int n) {
  std::vector<uint64_t> v;
  for (int i = 0; i < n; ++i) v.push_back(r.next_u64());
  return v;
}

TEST(Rng, SameSeedSameStream) { EXPECT_EQ(draws(Rng(42), 100), draws(Rng(42), 100)); }

TEST(Rng, DifferentSeedsDiffer) { EXPECT_NE(draws(Rng(1), 10), draws(Rng(2), 10)); }

TEST(Rng, DerivedStreamsDifferFromEachOtherAndParent) {
  Rng root(7);
  EXPECT_NE(draws(root.derive(0), 10), draws(root.derive(1), 10));
  EXPECT_NE(draws(root.derive(0), 10), draws(root, 10));
  EXPECT_EQ(draws(root.derive(3), 10), draws(Rng(7).derive(3), 10));
}

TEST(Rng, SplitMix64KnownValues) {
  // Reference values of SplitMix64 from seed 0 (Vigna's splitmix64.c).
  uint64_t x = 0;
  EXPECT_EQ(splitmix64(x), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(x), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(splitmix64(x), 0x06C45D188009454FULL);
}

TEST(Rng, StateRoundTripResumesExactly) {
  Rng a(11);
  for (int i = 0; i < 5; ++i) a.normal();  // leaves a spare normal cached
  const Rng::State saved = a.state();
  std::vector<double> first;
  for (int i = 0; i < 20; ++i) first.push_back(a.normal());
  Rng b(999);
  b.set_state(saved);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(b.normal(), first[i]);
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(3);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  // Mean 1/2 and variance 1/12; 6 standard errors of the mean.
  EXPECT_NEAR(sum / n, 0.5, 6 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum2 / n - std::pow(sum / n, 2), 1.0 / 12, 0.002);
}

TEST(Rng, NormalMoments) {
  Rng r(5);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 6 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 6 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 6 * std::sqrt(96.0 / n));  // Var(z^4) = 105 - 9
}

TEST(Rng, UniformIntIsUniform) {
  Rng r(9);
  const int k = 7, n = 70000;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) counts[r.uniform_int(k)]++;
  double chi2 = 0;
  for (int c : counts) chi2 += std::pow(c - n / double(k), 2) / (n / double(k));
  EXPECT_LT(chi2, 22.46);  // chi-square 6 dof, upper 0.001 quantile
}

}  // namespace
}  // namespace rlrepro
