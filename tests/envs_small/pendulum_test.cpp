#include "envs/classic/pendulum.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace rlrepro {
namespace {

Vec act(double u) { return Vec::Constant(1, u); }

// Independent form of Gymnasium's normalisation: x - 2 pi floor((x + pi) / (2 pi)).
double normalize_by_floor(double x) { return x - 2 * M_PI * std::floor((x + M_PI) / (2 * M_PI)); }

TEST(Pendulum, AngleNormalizeMatchesFlooredModulo) {
  for (double x : {0.0, 0.3, -0.3, 3.0, -3.0, 7.0, -4.0, 12.5, -12.5, 100.0})
    EXPECT_NEAR(angle_normalize(x), normalize_by_floor(x), 1e-12) << x;
  // pi maps to -pi (the interval is [-pi, pi)), as Python's % does.
  EXPECT_NEAR(angle_normalize(M_PI), -M_PI, 1e-15);
  EXPECT_NEAR(angle_normalize(-M_PI), -M_PI, 1e-15);
}

TEST(Pendulum, HandComputedStep) {
  PendulumEnv env(EnvOptions({{"reset_noise_scale", 0.0}}));
  env.reset(0);
  env.set_physical_state(0.3, -0.5);
  const auto r = env.step(act(1.0));
  // cost = 0.3^2 + 0.1 * 0.25 + 0.001 * 1; theta_dot' = -0.5 + (3*10/2 sin 0.3 + 3 * 1) * 0.05.
  const double thdot = -0.5 + (15.0 * std::sin(0.3) + 3.0) * 0.05;
  const double th = 0.3 + thdot * 0.05;
  EXPECT_NEAR(r.reward, -(0.09 + 0.025 + 0.001), 1e-15);
  EXPECT_DOUBLE_EQ(env.theta_dot(), thdot);
  EXPECT_DOUBLE_EQ(env.theta(), th);
  EXPECT_EQ(r.obs[0], static_cast<float>(std::cos(th)));  // float32 observation, as Gymnasium
  EXPECT_EQ(r.obs[1], static_cast<float>(std::sin(th)));
  EXPECT_EQ(r.obs[2], static_cast<float>(thdot));
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.truncated);
}

TEST(Pendulum, TorqueIsClippedInDynamicsAndCost) {
  PendulumEnv a, b;
  a.set_physical_state(1.0, 0.0);
  b.set_physical_state(1.0, 0.0);
  const double ra = a.step(act(5.0)).reward;
  const double rb = b.step(act(2.0)).reward;
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(a.theta_dot(), b.theta_dot());
  // Cost with u = 2: angle 1, velocity 0, torque 0.001 * 4.
  EXPECT_NEAR(ra, -(1.0 + 0.004), 1e-15);
  PendulumEnv c;
  c.set_physical_state(1.0, 0.0);
  c.step(act(-7.0));
  EXPECT_DOUBLE_EQ(c.theta_dot(), (15.0 * std::sin(1.0) - 6.0) * 0.05);
}

TEST(Pendulum, SpeedIsClippedBeforeItMovesTheAngle) {
  PendulumEnv env;
  env.set_physical_state(0.5, 7.9);
  env.step(act(2.0));
  EXPECT_EQ(env.theta_dot(), 8.0);
  EXPECT_DOUBLE_EQ(env.theta(), 0.5 + 8.0 * 0.05);
}

TEST(Pendulum, RewardUsesNormalisedPreStepAngle) {
  PendulumEnv env;
  env.set_physical_state(2 * M_PI + 0.1, 0.0);
  const double r = env.step(act(0.0)).reward;
  EXPECT_NEAR(r, -0.01, 1e-12);
}

TEST(Pendulum, GravityOption) {
  PendulumEnv env(EnvOptions({{"g", 9.81}}));
  env.set_physical_state(0.2, 0.0);
  env.step(act(0.0));
  EXPECT_DOUBLE_EQ(env.theta_dot(), 3 * 9.81 / 2 * std::sin(0.2) * 0.05);
}

TEST(Pendulum, ZeroNoiseResetIsUprightAtRest) {
  PendulumEnv env(EnvOptions({{"reset_noise_scale", 0.0}}));
  const Vec& o = env.reset(123);
  EXPECT_EQ(o[0], 1.0);
  EXPECT_EQ(o[1], 0.0);
  EXPECT_EQ(o[2], 0.0);
}

TEST(Pendulum, ResetDistributionBounds) {
  for (double scale : {1.0, 0.5}) {
    PendulumEnv env(EnvOptions({{"reset_noise_scale", scale}}));
    double max_th = 0, max_thdot = 0;
    env.reset(5);
    for (int i = 0; i < 2000; ++i) {
      env.reset();
      max_th = std::max(max_th, std::abs(env.theta()));
      max_thdot = std::max(max_thdot, std::abs(env.theta_dot()));
    }
    // U(-pi s, pi s) and U(-s, s): 2000 draws reach within 1% of the bound (miss prob 0.99^2000).
    EXPECT_LE(max_th, M_PI * scale);
    EXPECT_GT(max_th, 0.99 * M_PI * scale);
    EXPECT_LE(max_thdot, scale);
    EXPECT_GT(max_thdot, 0.99 * scale);
  }
}

TEST(Pendulum, TruncatesAt200NeverTerminates) {
  PendulumEnv env;
  env.reset(1);
  for (int t = 1; t <= 200; ++t) {
    const auto r = env.step(act(0.5));
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == 200) << t;
  }
  EXPECT_THROW(env.step(act(0.0)), Error);
}

}  // namespace
}  // namespace rlrepro
