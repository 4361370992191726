#include "envs/multigoal/multigoal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace rlrepro {
namespace {

Vec act(double a, double b) { return (Vec(2) << a, b).finished(); }

MultiGoalEnv first(EnvOptions o = {}) { return MultiGoalEnv(multigoal_config(), o); }
MultiGoalEnv second(EnvOptions o = {}) { return MultiGoalEnv(multigoal_repulsive_config(), o); }

TEST(MultiGoal, RewardAwayFromGoals) {
  auto env = first(EnvOptions({{"reset_noise_scale", 0.0}}));
  const Vec& o = env.reset(1);
  EXPECT_EQ(o[0], 0.0);
  EXPECT_EQ(o[1], 0.0);
  const auto r = env.step(act(0.5, 0.0));
  // s' = (0.5, 0): -30 * 0.25 - (5 - 0.5)^2 = -7.5 - 20.25.
  EXPECT_DOUBLE_EQ(r.reward, -27.75);
  EXPECT_FALSE(r.terminated);
}

TEST(MultiGoal, GoalBonusAndEndWithinDistanceOne) {
  auto env = first();
  env.set_position({4.2, 0.0});
  const auto r = env.step(act(0.7, 0.0));
  // s' = (4.9, 0), 0.1 from (5, 0): -30 * 0.49 - 0.01 + 10.
  EXPECT_NEAR(r.reward, -14.7 - 0.01 + 10.0, 1e-12);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
}

TEST(MultiGoal, ExactlyDistanceOneIsNotAGoal) {
  auto env = first();
  env.set_position({0.0, -3.5});
  const auto r = env.step(act(0.0, -0.5));  // s' = (0, -4): distance 1 from (0, -5), strict <
  EXPECT_DOUBLE_EQ(r.reward, -30 * 0.25 - 1.0);
  EXPECT_FALSE(r.terminated);
}

TEST(MultiGoal, WallsClipThePositionAndTheActionIsClipped) {
  auto env = first();
  env.set_position({6.5, -6.8});
  const auto r = env.step(act(3.0, -1.0));  // action clipped to (1, -1); s' = clip(7.5, -7.8) = (7, -7)
  EXPECT_EQ(env.position()[0], 7.0);
  EXPECT_EQ(env.position()[1], -7.0);
  // Closest goals (5, 0) and (0, -5) are both at squared distance 4 + 49 = 53; action cost 30 * 2.
  EXPECT_DOUBLE_EQ(r.reward, -60.0 - 53.0);
}

TEST(MultiGoal, ThirtyStepEpisodesTruncate) {
  auto env = first(EnvOptions({{"reset_noise_scale", 0.0}}));
  env.reset(0);
  for (int t = 1; t <= 30; ++t) {
    const auto r = env.step(act(0.0, 0.0));
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, t == 30);
  }
}

TEST(MultiGoal, StartDistributionHasSigmaPointOne) {
  auto env = first();
  env.reset(4);
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Vec& o = env.reset();
    sum += o[0] + o[1];
    sq += o[0] * o[0] + o[1] * o[1];
  }
  const double mean = sum / (2 * n), sd = std::sqrt(sq / (2 * n) - mean * mean);
  // Standard error of the sd estimate is 0.1 / sqrt(2 * 2n) ~ 0.00035; 5 standard errors.
  EXPECT_NEAR(sd, 0.1, 0.0018);
  EXPECT_NEAR(mean, 0.0, 0.0025);
}

TEST(MultiGoalRepulsive, RepulsiveTermInverseDistance) {
  auto env = second(EnvOptions({{"reset_noise_scale", 0.0}}));
  env.reset(0);
  const auto r = env.step(act(0.0, 0.0));
  // At the origin: closest goal at squared distance 4, closest repulsive point at distance 1.
  EXPECT_DOUBLE_EQ(r.reward, -4.0 - 1.0);
  auto scaled = second(EnvOptions({{"repulsive_coeff", 2.5}}));
  const auto sr = scaled.state_reward({0.0, 3.0});  // 2 from (0, 1)
  EXPECT_DOUBLE_EQ(sr.repulsive, -2.5 / 2.0);
  EXPECT_DOUBLE_EQ(sr.distance, -(4.0 + 9.0));
  // On a repulsive point the penalty is capped at -coeff / repulsive_min_distance.
  EXPECT_DOUBLE_EQ(env.state_reward({-1.0, 0.0}).repulsive, -10.0);
}

TEST(MultiGoalRepulsive, GoalsAtTwo) {
  auto env = second();
  const auto sr = env.state_reward({1.5, 0.0});
  EXPECT_EQ(sr.goal, 10.0);
  EXPECT_DOUBLE_EQ(sr.distance, -0.25);
  EXPECT_EQ(env.state_reward({1.0, 0.0}).goal, 0.0);  // exactly distance 1
}

TEST(MultiGoal, RewardMapCsv) {
  auto env = first();
  const std::string csv = multigoal_reward_map_csv(env, 3, 5.0);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,reward_distance,reward_repulsive,reward_goal,state_reward");
  int rows = 0;
  bool saw_goal = false;
  while (std::getline(in, line)) {
    ++rows;
    if (line == "5,0,-0,0,10,10") saw_goal = true;
    if (rows == 1) {
      EXPECT_EQ(line, "-5,-5,-25,0,0,-25");  // (-5,-5): squared distance 25 to (-5,0)
    }
  }
  EXPECT_EQ(rows, 9);
  EXPECT_TRUE(saw_goal) << csv;
}

}  // namespace
}  // namespace rlrepro
