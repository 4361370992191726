// The Ornstein-Uhlenbeck exploration process against its closed-form stationary law (derived in
// impl/algos/common/exploration_noise.hpp): x_{k+1} - mu = phi (x_k - mu) + sigma sqrt(dt) eps_k with
// phi = 1 - theta dt, so Var_inf = sigma^2 dt / (1 - phi^2) = sigma^2 / (theta (2 - theta dt)) and the
// lag-1 autocorrelation is phi; both tend to the continuous process's sigma^2 / (2 theta) as dt -> 0.
#include <cmath>

#include <gtest/gtest.h>

#include "algos/common/exploration_noise.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {
namespace {

struct ChainStats {
  double mean = 0, var = 0, lag1 = 0;
};

ChainStats run_chain(OrnsteinUhlenbeckNoise& ou, Rng& rng, int burn_in, int n) {
  for (int k = 0; k < burn_in; ++k) ou.sample(rng);
  double s = 0, s2 = 0, cross = 0, prev = ou.state()[0];
  for (int k = 0; k < n; ++k) {
    const double x = ou.sample(rng)[0];
    s += x;
    s2 += x * x;
    cross += x * prev;
    prev = x;
  }
  ChainStats c;
  c.mean = s / n;
  c.var = s2 / n - c.mean * c.mean;
  c.lag1 = (cross / n - c.mean * c.mean) / c.var;
  return c;
}

TEST(OrnsteinUhlenbeck, StationaryVarianceAndAutocorrelationOfTheDiscretisation) {
  // Lillicrap's theta 0.15, sigma 0.2 at dt = 1: Var_inf = 0.04 / (0.15 * 1.85) = 0.144144...,
  // against sigma^2 / (2 theta) = 0.1333 for the continuous process (8% apart).
  OrnsteinUhlenbeckNoise ou(1, 0.15, 0.2, 1.0);
  EXPECT_NEAR(ou.stationary_variance(), 0.04 / (0.15 * 1.85), 1e-15);
  Rng rng(1);
  const int n = 2000000;
  const ChainStats c = run_chain(ou, rng, 1000, n);
  // Standard errors for an AR(1) with phi = 0.85: the sample variance has relative s.e.
  // sqrt(2 (1 + phi^2) / ((1 - phi^2) n)) = 0.0025; the mean s.e. sqrt(Var (1 + phi)/((1 - phi) n)) = 0.00094;
  // the lag-1 estimate s.e. about sqrt((1 - phi^2) / n) = 0.00037. Tolerances are 4 s.e.
  EXPECT_NEAR(c.var / ou.stationary_variance(), 1.0, 4 * 0.0025);
  EXPECT_NEAR(c.mean, 0.0, 4 * 0.00094);
  EXPECT_NEAR(c.lag1, 0.85, 4 * 0.00037);
  EXPECT_GT(std::abs(c.var - 0.04 / 0.3), 10 * 0.0025 * 0.144);  // the dt = 1 law, not the continuous one
}

TEST(OrnsteinUhlenbeck, SmallStepApproachesTheContinuousVariance) {
  // dt = 0.01: Var_inf = 0.04 / (0.15 (2 - 0.0015)) = 0.13350, within 0.08% of 0.04 / 0.3; phi = 0.9985,
  // so the chain is long-memory: n = 4e6 steps give a relative s.e. of sqrt(2 (1+phi^2)/((1-phi^2) n)) = 0.018.
  OrnsteinUhlenbeckNoise ou(1, 0.15, 0.2, 0.01);
  EXPECT_NEAR(ou.stationary_variance(), 0.04 / 0.3, 0.001 * 0.04 / 0.3);
  Rng rng(2);
  const ChainStats c = run_chain(ou, rng, 20000, 4000000);
  EXPECT_NEAR(c.var / (0.04 / 0.3), 1.0, 4 * 0.018);
  EXPECT_NEAR(c.lag1, 0.9985, 0.0005);
}

TEST(OrnsteinUhlenbeck, StartsAndResetsAtTheMeanAndCheckpointsItsState) {
  OrnsteinUhlenbeckNoise ou(3, 0.15, 0.2);
  EXPECT_EQ(ou.state(), Eigen::VectorXd::Zero(3));
  Rng rng(3), copy(3);
  const Eigen::VectorXd first = ou.sample(rng);
  // One step from mu = 0: x_1 = sigma sqrt(dt) eps, drawn in dimension order.
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(first[i], 0.2 * copy.normal());
  ou.sample(rng);
  ArchiveWriter w;
  ou.save(w, "ou");
  const Eigen::VectorXd saved = ou.state();
  OrnsteinUhlenbeckNoise other(3, 0.15, 0.2);
  other.load(ArchiveReader::from_bytes(w.serialize(), "test"), "ou");
  EXPECT_EQ(other.state(), saved);
  ou.reset();
  EXPECT_EQ(ou.state(), Eigen::VectorXd::Zero(3));
  EXPECT_THROW(OrnsteinUhlenbeckNoise(1, 2.5, 0.2, 1.0), Error);  // theta dt >= 2: unstable
}

}  // namespace
}  // namespace rlrepro::algos
