#include "envs/classic/cartpole.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace rlrepro {
namespace {

Vec act(int a) { return Vec::Constant(1, a); }

TEST(CartPole, HandComputedStepFromRest) {
  CartPoleEnv env(EnvOptions({{"reset_noise_scale", 0.0}}));
  const Vec& o0 = env.reset(3);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(o0[i], 0.0);
  const auto r = env.step(act(1));
  // At rest and upright: temp = F / M; thetaacc = -temp / (l (4/3 - m / M)); xacc = temp - m l thetaacc / M.
  const double temp = 10.0 / 1.1;
  const double thetaacc = -temp / (0.5 * (4.0 / 3.0 - 0.1 / 1.1));
  const double xacc = temp - 0.05 * thetaacc / 1.1;
  const auto& s = env.physical_state();
  EXPECT_EQ(s[0], 0.0);  // Euler: position moves with the pre-step velocity (0)
  EXPECT_NEAR(s[1], 0.02 * xacc, 1e-15);
  EXPECT_EQ(s[2], 0.0);
  EXPECT_NEAR(s[3], 0.02 * thetaacc, 1e-15);
  EXPECT_EQ(r.obs[1], static_cast<float>(s[1]));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(r.terminated);
}

TEST(CartPole, EulerMovesPositionsWithOldVelocities) {
  CartPoleEnv env;
  env.set_physical_state({0.1, 0.5, 0.02, -0.3});
  env.step(act(0));
  EXPECT_DOUBLE_EQ(env.physical_state()[0], 0.1 + 0.02 * 0.5);
  EXPECT_DOUBLE_EQ(env.physical_state()[2], 0.02 + 0.02 * -0.3);
}

TEST(CartPole, PositionThresholdIsStrict) {
  for (double sign : {1.0, -1.0}) {
    CartPoleEnv at;
    at.set_physical_state({sign * 2.4, 0.0, 0.0, 0.0});  // stays at exactly +-2.4: not past it
    EXPECT_FALSE(at.step(act(sign > 0 ? 1 : 0)).terminated);
    CartPoleEnv past;
    past.set_physical_state({sign * 2.4, sign * 0.001, 0.0, 0.0});
    const auto r = past.step(act(0));
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.reward, 1.0);  // the terminating step is rewarded too
  }
}

TEST(CartPole, AngleThresholdIsTwelveDegreesStrict) {
  const double thr = 12 * 2 * M_PI / 360;
  for (double sign : {1.0, -1.0}) {
    CartPoleEnv at;
    at.set_physical_state({0.0, 0.0, sign * thr, 0.0});
    EXPECT_FALSE(at.step(act(1)).terminated);
    CartPoleEnv past;
    past.set_physical_state({0.0, 0.0, sign * thr, sign * 0.001});
    EXPECT_TRUE(past.step(act(1)).terminated);
  }
}

TEST(CartPole, TruncatesAt500) {
  CartPoleEnv env;
  env.reset(0);
  for (int t = 1; t <= 500; ++t) {
    env.set_physical_state({0, 0, 0, 0});  // keep it balanced so only the clock can end it
    const auto r = env.step(act(t % 2));
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == 500);
  }
}

TEST(CartPole, DiscreteActionErrors) {
  CartPoleEnv env;
  env.reset(0);
  for (double bad : {2.0, -1.0, 0.5}) {
    try {
      env.step(Vec::Constant(1, bad));
      FAIL() << bad;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("CartPole-v1 step 1"), std::string::npos) << m;
      EXPECT_NE(m.find("discrete action"), std::string::npos) << m;
    }
  }
}

TEST(CartPole, ResetDistributionBounds) {
  CartPoleEnv env;
  env.reset(9);
  double mx = 0;
  for (int i = 0; i < 1000; ++i) {
    env.reset();
    for (double v : env.physical_state()) mx = std::max(mx, std::abs(v));
  }
  EXPECT_LE(mx, 0.05);
  EXPECT_GT(mx, 0.0499);  // 4000 draws of U(-0.05, 0.05) reach within 0.2% of the bound
}

}  // namespace
}  // namespace rlrepro
