// The observation normaliser's statistics against a two-pass mean / population variance, its
// parallel merge against the statistics of the concatenated data, and VecNormalize's transforms.
#include "algos/ppo/running_mean_std.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace rlrepro::algos {
namespace {

struct TwoPass {
  Eigen::VectorXd mean, var;
};

// Independent computation: mean first, then the mean squared deviation (population variance).
TwoPass two_pass(const std::vector<Eigen::VectorXd>& xs) {
  const Eigen::Index d = xs[0].size();
  TwoPass t{Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d)};
  for (const auto& x : xs) t.mean += x;
  t.mean /= double(xs.size());
  for (const auto& x : xs) t.var += (x - t.mean).cwiseAbs2();
  t.var /= double(xs.size());
  return t;
}

std::vector<Eigen::VectorXd> samples(int n, int d, uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd x(d);
    for (int j = 0; j < d; ++j) x[j] = rng.normal(3.0 * j - 2.0, 0.5 + j);  // offsets and scales differ
    xs.push_back(x);
  }
  return xs;
}

TEST(RunningMeanStd, SampleBySampleEqualsTwoPassWithoutPrior) {
  const auto xs = samples(1000, 3, 1);
  RunningMeanStd rms(3, 0.0);
  for (const auto& x : xs) rms.update(x);
  const TwoPass t = two_pass(xs);
  EXPECT_DOUBLE_EQ(rms.count(), 1000.0);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(rms.mean()[j], t.mean[j], 1e-12 * (1 + std::abs(t.mean[j])));
    EXPECT_NEAR(rms.var()[j], t.var[j], 1e-11 * t.var[j]);
  }
}

TEST(RunningMeanStd, PriorActsAsAPseudoBatchOfMeanZeroVarianceOne) {
  // SB3's start (mean 0, var 1, count 1e-4) merged with data of two-pass moments (m, v, n):
  // mean = n m / (n + c), var = (c + n v + m^2 c n / (n + c)) / (n + c).
  const auto xs = samples(50, 2, 2);
  const double c = 1e-4, n = 50;
  RunningMeanStd rms(2, c);
  for (const auto& x : xs) rms.update(x);
  const TwoPass t = two_pass(xs);
  for (int j = 0; j < 2; ++j) {
    const double m = t.mean[j], v = t.var[j];
    EXPECT_NEAR(rms.mean()[j], n * m / (n + c), 1e-12 * (1 + std::abs(m)));
    EXPECT_NEAR(rms.var()[j], (c + n * v + m * m * c * n / (n + c)) / (n + c), 1e-11 * v);
  }
}

TEST(RunningMeanStd, MergeEqualsStatisticsOfTheConcatenation) {
  const auto a = samples(300, 2, 3), b = samples(700, 2, 4);
  RunningMeanStd ra(2, 0.0), rb(2, 0.0);
  for (const auto& x : a) ra.update(x);
  for (const auto& x : b) rb.update(x);
  ra.merge(rb);
  std::vector<Eigen::VectorXd> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const TwoPass t = two_pass(all);
  EXPECT_DOUBLE_EQ(ra.count(), 1000.0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(ra.mean()[j], t.mean[j], 1e-12 * (1 + std::abs(t.mean[j])));
    EXPECT_NEAR(ra.var()[j], t.var[j], 1e-11 * t.var[j]);
  }
}

TEST(RunningMeanStd, NormalisesAndClipsLikeVecNormalize) {
  RunningMeanStd rms(2, 0.0);
  Eigen::VectorXd x(2);
  x << 1.0, 10.0;
  rms.update(x);
  x << 3.0, 10.0;
  rms.update(x);  // mean (2, 10), var (1, 0)
  Eigen::VectorXd in(2), out(2);
  in << 4.0, 10.5;
  normalize_observation(rms, 1e-8, 10.0, in, out);
  EXPECT_NEAR(out[0], 2.0 / std::sqrt(1.0 + 1e-8), 1e-12);  // (4 - 2) / sqrt(1 + eps)
  EXPECT_DOUBLE_EQ(out[1], 10.0);                           // 0.5 / sqrt(1e-8) = 5000, clipped to 10
}

TEST(RewardScaler, DividesByTheStdOfTheDiscountedReturnAndRestartsIt) {
  // gamma 0.5, rewards 1, 1 (episode ends), 2. Returns fed to the statistics: 1, 1.5, then 2
  // after the restart. The scalar statistics start at mean 0, var 1, count 1e-4.
  RewardScaler s(0.5, 1e-8, 10.0);
  RunningMeanStd ref(1);  // the same statistics, fed by hand
  Eigen::VectorXd r(1);
  r[0] = 1.0;
  ref.update(r);
  // After one return the variance is ~1e-4, so 1 / std ~ 70 is clipped to 10.
  EXPECT_DOUBLE_EQ(s.scale(1.0, false), std::clamp(1.0 / std::sqrt(ref.var()[0] + 1e-8), -10.0, 10.0));
  r[0] = 1.5;
  ref.update(r);
  EXPECT_DOUBLE_EQ(s.scale(1.0, true), std::clamp(1.0 / std::sqrt(ref.var()[0] + 1e-8), -10.0, 10.0));
  EXPECT_EQ(s.running_return(), 0.0);
  r[0] = 2.0;
  ref.update(r);
  EXPECT_DOUBLE_EQ(s.scale(2.0, false), std::clamp(2.0 / std::sqrt(ref.var()[0] + 1e-8), -10.0, 10.0));
}

}  // namespace
}  // namespace rlrepro::algos
