// The drawn initial temperature (initial_log_alpha_sd, nnabla-rl's AdjustableTemperature): across
// seeds, log alpha at the start is N(log initial_alpha, sd^2), and the networks are those of the
// same seed's run that starts at initial_alpha exactly.
#include <cmath>

#include <gtest/gtest.h>

#include "algos/sac/sac_core.hpp"
#include "support.hpp"

namespace rlrepro::algos {
namespace {

using testing::tiny_settings;

TEST(SacInitialTemperature, TheDrawnStartIsNormalInLogAlphaAndLeavesTheNetworksAlone) {
  SacSettings fixed = tiny_settings();
  fixed.initial_alpha = 0.5;
  SacSettings drawn = fixed;
  drawn.initial_log_alpha_sd = 1.0;
  const int seeds = 400;
  double sum = 0, sq = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    Rng init_a(seed, 1), init_b(seed, 1);
    SacCore<double> a(fixed, 3, 2, 6, init_a);
    SacCore<double> b(drawn, 3, 2, 6, init_b);
    EXPECT_DOUBLE_EQ(a.log_alpha(), std::log(0.5));
    ASSERT_EQ(a.policy().net().params(), b.policy().net().params()) << "seed " << seed;
    ASSERT_EQ(a.critic(0).net().params(), b.critic(0).net().params()) << "seed " << seed;
    ASSERT_EQ(a.critic(1).net().params(), b.critic(1).net().params()) << "seed " << seed;
    const double d = b.log_alpha() - std::log(0.5);
    sum += d;
    sq += d * d;
  }
  // N(0, 1) in the shift: mean within 5 standard errors, variance within 5 of its standard errors.
  const double mean = sum / seeds, var = (sq - seeds * mean * mean) / (seeds - 1);
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(double(seeds)));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / (seeds - 1)));
}

TEST(SacInitialTemperature, AFixedTemperatureIgnoresTheDraw) {
  SacSettings s = tiny_settings();
  s.auto_alpha = false;
  s.alpha = 0.2;
  s.initial_log_alpha_sd = 1.0;
  Rng init(3, 1);
  SacCore<double> core(s, 3, 2, 6, init);
  EXPECT_DOUBLE_EQ(core.log_alpha(), std::log(0.2));
}

}  // namespace
}  // namespace rlrepro::algos
