// Termination rules of ENV-SPECS.md B3 and the time limit. Bound strictness is tested exactly:
// a deterministic step is taken once to learn the post-step value v of the checked coordinate;
// the same step is then replayed with the bound set to v itself and to the next double beyond it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The post-step value of qpos[index] after one zero-action step from the nominal state.
double post_step_qpos(const std::string& env_name, int index, EnvOptions opts = test::no_noise()) {
  auto env = test::make_mujoco(env_name, opts);
  env->reset(0);
  env->step(Vec::Zero(env->model()->nu));
  return env->data()->qpos[index];
}

bool terminates_with(const std::string& env_name, const std::string& key, double value) {
  EnvOptions opts = test::no_noise();
  opts.set(key, value);
  auto env = test::make_mujoco(env_name, opts);
  env->reset(0);
  return env->step(Vec::Zero(env->model()->nu)).terminated;
}

TEST(MujocoTermination, HopperBoundsAreStrict) {
  const double z = post_step_qpos("Hopper-v4", 1);
  EXPECT_TRUE(terminates_with("Hopper-v4", "healthy_z_range_min", z));  // z > min fails at equality
  EXPECT_FALSE(terminates_with("Hopper-v4", "healthy_z_range_min", std::nextafter(z, -kInf)));
  EXPECT_TRUE(terminates_with("Hopper-v4", "healthy_z_range_max", z));
  EXPECT_FALSE(terminates_with("Hopper-v4", "healthy_z_range_max", std::nextafter(z, kInf)));
  const double angle = post_step_qpos("Hopper-v4", 2);
  ASSERT_NE(angle, 0.0);
  const char* side = angle > 0 ? "healthy_angle_range_max" : "healthy_angle_range_min";
  EXPECT_TRUE(terminates_with("Hopper-v4", side, angle));
  EXPECT_FALSE(terminates_with("Hopper-v4", side, std::nextafter(angle, angle > 0 ? kInf : -kInf)));
  // The state range covers qpos[2:] and qvel: the thigh angle is one of them.
  const double thigh = post_step_qpos("Hopper-v4", 3);
  ASSERT_NE(thigh, 0.0);
  const char* state_side = thigh > 0 ? "healthy_state_range_max" : "healthy_state_range_min";
  // Other entries (velocities) may lie further out than the thigh angle; only the equality case
  // is certain to terminate.
  EXPECT_TRUE(terminates_with("Hopper-v4", state_side, thigh));
}

TEST(MujocoTermination, HopperDefaultBounds) {
  auto env = test::make_mujoco("Hopper-v4", test::no_noise());
  env->reset(0);
  EXPECT_FALSE(env->step(Vec::Zero(3)).terminated);  // upright at z = 1.25
  env->reset(0);
  env->data()->qpos[1] = 0.6;  // torso well below 0.7
  mj_forward(env->model(), env->data());
  EXPECT_TRUE(env->step(Vec::Zero(3)).terminated);
  env->reset(0);
  env->data()->qvel[4] = 150;  // |qvel| >= 100
  mj_forward(env->model(), env->data());
  EXPECT_TRUE(env->step(Vec::Zero(3)).terminated);
  env->reset(0);
  env->data()->qpos[2] = 0.3;  // torso pitched past 0.2 rad
  mj_forward(env->model(), env->data());
  const auto r = env->step(Vec::Zero(3));
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward - test::info_value(r.info, "reward_forward") - test::info_value(r.info, "reward_ctrl"),
            1.0);  // healthy reward paid on the terminating step
}

TEST(MujocoTermination, Walker2dBoundsAreStrict) {
  const double z = post_step_qpos("Walker2d-v4", 1);
  EXPECT_TRUE(terminates_with("Walker2d-v4", "healthy_z_range_min", z));
  EXPECT_FALSE(terminates_with("Walker2d-v4", "healthy_z_range_min", std::nextafter(z, -kInf)));
  EXPECT_TRUE(terminates_with("Walker2d-v4", "healthy_z_range_max", z));
  EXPECT_FALSE(terminates_with("Walker2d-v4", "healthy_z_range_max", std::nextafter(z, kInf)));
  auto env = test::make_mujoco("Walker2d-v4", test::no_noise());
  env->reset(0);
  env->data()->qpos[1] = 2.5;  // above the default 2.0
  mj_forward(env->model(), env->data());
  EXPECT_TRUE(env->step(Vec::Zero(6)).terminated);
}

TEST(MujocoTermination, AntBoundsAreInclusive) {
  const double z = post_step_qpos("Ant-v4", 2);
  EXPECT_FALSE(terminates_with("Ant-v4", "healthy_z_range_min", z));  // min <= z holds at equality
  EXPECT_TRUE(terminates_with("Ant-v4", "healthy_z_range_min", std::nextafter(z, kInf)));
  EXPECT_FALSE(terminates_with("Ant-v4", "healthy_z_range_max", z));
  EXPECT_TRUE(terminates_with("Ant-v4", "healthy_z_range_max", std::nextafter(z, -kInf)));
}

TEST(MujocoTermination, HumanoidBoundsAreStrict) {
  const double z = post_step_qpos("Humanoid-v4", 2);
  EXPECT_TRUE(terminates_with("Humanoid-v4", "healthy_z_range_min", z));
  EXPECT_FALSE(terminates_with("Humanoid-v4", "healthy_z_range_min", std::nextafter(z, -kInf)));
}

TEST(MujocoTermination, TerminateWhenUnhealthyOff) {
  EnvOptions o = test::no_noise();
  o.set("terminate_when_unhealthy", 0);
  auto env = test::make_mujoco("Hopper-v4", o);
  env->reset(0);
  env->data()->qpos[1] = 0.6;
  mj_forward(env->model(), env->data());
  const auto r = env->step(Vec::Zero(3));
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(test::info_value(r.info, "reward_survive"), 0.0);  // unhealthy, and not terminating
}

TEST(MujocoTermination, InvertedPendulumPastPointTwoRadians) {
  auto env = test::make_mujoco("InvertedPendulum-v4", test::no_noise());
  env->reset(0);
  env->data()->qpos[1] = 0.15;  // tilted: it falls under gravity with no action
  mj_forward(env->model(), env->data());
  int steps = 0;
  for (;;) {
    const auto r = env->step(Vec::Zero(1));
    ++steps;
    ASSERT_EQ(r.obs[1], env->data()->qpos[1]);
    if (r.terminated) {
      EXPECT_GT(std::abs(r.obs[1]), 0.2);
      break;
    }
    EXPECT_LE(std::abs(r.obs[1]), 0.2);
    ASSERT_LT(steps, 100);
  }
  env->reset(0);
  env->data()->qpos[1] = 0.25;
  mj_forward(env->model(), env->data());
  EXPECT_TRUE(env->step(Vec::Zero(1)).terminated);
}

TEST(MujocoTermination, InvertedDoublePendulumAtTipHeightOne) {
  auto env = test::make_mujoco("InvertedDoublePendulum-v4", test::no_noise());
  env->reset(0);
  env->data()->qpos[1] = 0.3;
  mj_forward(env->model(), env->data());
  int steps = 0;
  for (;;) {
    const auto r = env->step(Vec::Zero(1));
    ++steps;
    const double z_tip = env->data()->site_xpos[2];  // as the last mj_step left it (lagged)
    if (r.terminated) {
      EXPECT_LE(z_tip, 1.0);
      break;
    }
    EXPECT_GT(z_tip, 1.0);
    ASSERT_LT(steps, 200);
  }
}

TEST(MujocoTermination, HalfCheetahTruncatesAtStep1000NeverTerminates) {
  auto env = test::make_mujoco("HalfCheetah-v4");
  env->reset(5);
  Rng rng(5);
  for (int t = 1; t <= 1000; ++t) {
    const auto r = env->step(test::uniform_action(*env, rng));
    ASSERT_FALSE(r.terminated) << t;
    ASSERT_EQ(r.truncated, t == 1000) << t;
    ASSERT_EQ(env->episode_step(), t);
  }
  env->reset();
  EXPECT_EQ(env->episode_step(), 0);
  EXPECT_FALSE(env->step(Vec::Zero(6)).truncated);
}

}  // namespace
}  // namespace rlrepro
