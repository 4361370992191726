// Unit tests of the pieces checks 7 and 9 build on: edge cases of the sum-tree, PER helpers and GAE.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algos/gae.hpp"
#include "core/error.hpp"
#include "replay/per_weights.hpp"
#include "replay/sum_tree.hpp"

namespace rlrepro {
namespace {

TEST(SumTree, PrefixSamplingSkipsZeroPrioritiesAtEveryBoundary) {
  replay::SumTree t(5);  // not a power of two: 3 padding leaves of priority 0
  const double p[5] = {0.0, 2.0, 0.0, 1.0, 0.0};
  for (size_t i = 0; i < 5; ++i) t.set(i, p[i]);
  EXPECT_EQ(t.total(), 3.0);
  EXPECT_EQ(t.find_prefix(0.0), 1u);
  EXPECT_EQ(t.find_prefix(1.999), 1u);
  EXPECT_EQ(t.find_prefix(2.0), 3u);
  EXPECT_EQ(t.find_prefix(3.0), 3u);        // u = total (rounding at the top) still lands on a real slot
  EXPECT_EQ(t.find_prefix(1e9), 3u);
  EXPECT_EQ(t.min_priority(), 0.0);
  EXPECT_EQ(t.size(), 5u);
}

TEST(SumTree, MinAndTotalFollowUpdates) {
  replay::SumTree t(3);
  EXPECT_TRUE(std::isinf(t.min_priority()));
  t.set(0, 4.0);
  t.set(1, 1.0);
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.min_priority(), 1.0);
  t.set(1, 5.0);  // the old minimum is overwritten
  EXPECT_EQ(t.min_priority(), 4.0);
  EXPECT_EQ(t.total(), 9.0);
  EXPECT_TRUE(t.consistent());
}

TEST(SumTree, RejectsBadInput) {
  EXPECT_THROW(replay::SumTree(0), Error);
  replay::SumTree t(2);
  EXPECT_THROW(t.find_prefix(0.0), Error);  // total 0
  EXPECT_THROW(t.set(2, 1.0), Error);
  EXPECT_THROW(t.set(0, -1.0), Error);
  EXPECT_THROW(t.set(0, NAN), Error);
}

TEST(Per, PriorityFloorAndValidation) {
  replay::PerConfig c;
  EXPECT_DOUBLE_EQ(replay::per_priority(0.0, c), std::pow(1e-6, 0.6));
  EXPECT_DOUBLE_EQ(replay::per_priority(-2.0, c), std::pow(2.0 + 1e-6, 0.6));
  c.epsilon = 0.0;
  EXPECT_THROW(replay::validate(c), Error);
  EXPECT_THROW(replay::per_beta(-1, replay::PerConfig{}), Error);
  replay::SumTree t(2);
  t.set(0, 1.0);
  t.set(1, 4.0);
  const std::vector<size_t> idx{0, 1};
  std::vector<double> w(2);
  replay::importance_weights(t, idx, 0.5, w);
  // P = (0.2, 0.8), N = 2: (N P)^-0.5 = (1/sqrt(0.4), 1/sqrt(1.6)); divided by the max: (1, 0.5).
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
}

TEST(Gae, FloatMatchesDoubleAndLengthsAreChecked) {
  const std::vector<double> r{1, -1, 2}, v{0.5, 0.2, -0.3}, nv{0.2, -0.3, 0.7};
  const std::vector<uint8_t> term{0, 0, 0}, trunc{0, 0, 1};
  std::vector<double> a(3), ret(3);
  algos::compute_gae<double>(r, v, nv, term, trunc, 0.99, 0.95, a, ret);
  const std::vector<float> rf(r.begin(), r.end()), vf(v.begin(), v.end()), nvf(nv.begin(), nv.end());
  std::vector<float> af(3), retf(3);
  algos::compute_gae<float>(rf, vf, nvf, term, trunc, 0.99f, 0.95f, af, retf);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(af[i], a[i], 1e-5);
    EXPECT_NEAR(retf[i], a[i] + v[i], 1e-5);
  }
  std::vector<double> short_out(2);
  EXPECT_THROW(algos::compute_gae<double>(r, v, nv, term, trunc, 0.99, 0.95, short_out, ret), Error);
  EXPECT_THROW(algos::compute_gae<double>(r, v, nv, term, trunc, 1.5, 0.95, a, ret), Error);
}

}  // namespace
}  // namespace rlrepro
