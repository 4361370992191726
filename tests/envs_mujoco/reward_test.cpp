// Reward identities on hand-built states: every expected value is recomputed here from the raw
// simulator arrays (qpos, xpos, xipos, site_xpos) before and after the step, with the spec's
// weights (ENV-SPECS.md B2), independently of the env's own bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

double sum_sq(const Vec& a) {
  double s = 0;
  for (int i = 0; i < a.size(); ++i) s += a[i] * a[i];
  return s;
}

TEST(MujocoReward, HalfCheetahMovingForwardEarnsTheForwardTerm) {
  auto env = test::make_mujoco("HalfCheetah-v4", test::no_noise());
  env->reset(0);
  mjData* d = env->data();
  d->qvel[0] = 2.0;  // push the torso forward
  mj_forward(env->model(), d);
  const double x0 = d->qpos[0];
  Vec a(6);
  a << 0.5, -0.5, 0.25, 0.1, -1.5, 0.0;  // one entry outside ctrlrange: costs use the raw action
  const auto r = env->step(a);
  const double x1 = d->qpos[0];
  const double expected = (x1 - x0) / 0.05 - 0.1 * sum_sq(a);
  EXPECT_NEAR(r.reward, expected, 1e-12);
  EXPECT_GT((x1 - x0) / 0.05, 0.5);  // it did move forward
  EXPECT_NEAR(test::info_value(r.info, "reward_run"), (x1 - x0) / 0.05, 1e-12);
  EXPECT_NEAR(test::info_value(r.info, "reward_ctrl"), -0.1 * sum_sq(a), 1e-15);
  EXPECT_EQ(test::info_value(r.info, "x_position"), x1);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(d->ctrl[4], -1.5);  // written unclipped
}

TEST(MujocoReward, HopperAndWalkerRewardIsForwardPlusHealthyMinusCtrl) {
  for (const char* name : {"Hopper-v4", "Walker2d-v4"}) {
    SCOPED_TRACE(name);
    auto env = test::make_mujoco(name, test::no_noise());
    env->reset(0);
    mjData* d = env->data();
    d->qvel[0] = 1.0;
    mj_forward(env->model(), d);
    const double x0 = d->qpos[0];
    Vec a = Vec::Constant(env->model()->nu, 0.3);
    const auto r = env->step(a);
    EXPECT_NEAR(r.reward, (d->qpos[0] - x0) / 0.008 + 1.0 - 1e-3 * sum_sq(a), 1e-12);
    EXPECT_EQ(test::info_value(r.info, "reward_survive"), 1.0);
    EXPECT_FALSE(r.terminated);
  }
}

TEST(MujocoReward, SwimmerForwardAndCtrl) {
  auto env = test::make_mujoco("Swimmer-v4", test::no_noise());
  env->reset(0);
  mjData* d = env->data();
  d->qvel[0] = 0.5;
  mj_forward(env->model(), d);
  const double x0 = d->qpos[0];
  Vec a(2);
  a << 1.0, -0.5;
  const auto r = env->step(a);
  EXPECT_NEAR(r.reward, (d->qpos[0] - x0) / 0.04 - 1e-4 * 1.25, 1e-12);
  EXPECT_GT(d->qpos[0] - x0, 0.0);
}

TEST(MujocoReward, AntUsesTheTorsoBodyFrameAndContactCost) {
  EnvOptions o = test::no_noise();
  o.set("use_contact_forces", 1);
  auto env = test::make_mujoco("Ant-v4", o);
  env->reset(0);
  mjData* d = env->data();
  const int torso = mj_name2id(env->model(), mjOBJ_BODY, "torso");
  const double x0 = d->xpos[3 * torso];
  Vec a = Vec::Constant(8, 0.2);
  for (int t = 0; t < 10; ++t) env->step(a);  // let it land so that contact forces exist
  const double xb = d->xpos[3 * torso];
  const auto r = env->step(a);
  double contact = 0;
  for (int i = 0; i < 6 * env->model()->nbody; ++i) {
    const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
    contact += f * f;
  }
  EXPECT_GT(contact, 0.0);
  const double healthy = 1.0;  // paid on every step while terminate_when_unhealthy is on
  EXPECT_NEAR(r.reward, (d->xpos[3 * torso] - xb) / 0.05 + healthy - 0.5 * sum_sq(a) - 5e-4 * contact, 1e-12);
  EXPECT_NEAR(test::info_value(r.info, "reward_contact"), -5e-4 * contact, 1e-15);
  EXPECT_NE(x0, xb);
}

TEST(MujocoReward, HumanoidUsesTheMassWeightedCentre) {
  auto env = test::make_mujoco("Humanoid-v4", test::no_noise());
  env->reset(0);
  mjData* d = env->data();
  const mjModel* m = env->model();
  d->qvel[0] = 1.0;
  mj_forward(m, d);
  auto com_x = [&] {
    double num = 0, den = 0;
    for (int b = 0; b < m->nbody; ++b) {
      num += m->body_mass[b] * d->xipos[3 * b];
      den += m->body_mass[b];
    }
    return num / den;
  };
  const double c0 = com_x();
  Vec a = Vec::Constant(17, 0.1);
  a[3] = 0.9;  // outside ctrlrange: the cost charges data.ctrl, i.e. the raw value
  const auto r = env->step(a);
  EXPECT_NEAR(r.reward, 1.25 * (com_x() - c0) / 0.015 + 5.0 - 0.1 * sum_sq(a), 1e-10);
  EXPECT_GT(com_x() - c0, 0.0);
}

TEST(MujocoReward, InvertedDoublePendulumAtTheNominalState) {
  auto env = test::make_mujoco("InvertedDoublePendulum-v4", test::no_noise());
  const Vec& obs = env->reset(0);
  // Closed form at qpos0: tip straight up at height 2 * 0.6; sin = 0, cos = 1.
  EXPECT_NEAR(env->data()->site_xpos[2], 1.2, 1e-15);
  EXPECT_EQ(obs[0], 0.0);
  EXPECT_EQ(obs[3], 1.0);
  EXPECT_EQ(obs[4], 1.0);
  const auto r = env->step(Vec::Zero(1));
  const double* tip = env->data()->site_xpos;
  const double v1 = env->data()->qvel[1], v2 = env->data()->qvel[2];
  EXPECT_NEAR(r.reward, 10 - (0.01 * tip[0] * tip[0] + (tip[2] - 2) * (tip[2] - 2)) - (1e-3 * v1 * v1 + 5e-3 * v2 * v2),
              1e-12);
  EXPECT_NEAR(r.reward, 10 - 0.64, 1e-3);  // one step barely moves an upright pendulum
  EXPECT_FALSE(r.terminated);
}

TEST(MujocoReward, WeightsAreOptions) {
  EnvOptions o = test::no_noise();
  o.set("forward_reward_weight", 0.0);
  o.set("ctrl_cost_weight", 2.0);
  auto env = test::make_mujoco("HalfCheetah-v4", o);
  env->reset(0);
  const auto r = env->step(Vec::Constant(6, 0.5));
  EXPECT_NEAR(r.reward, -2.0 * 6 * 0.25, 1e-15);
  EnvOptions h = test::no_noise();
  h.set("healthy_reward", 3.0);
  auto hopper = test::make_mujoco("Hopper-v4", h);
  hopper->reset(0);
  EXPECT_EQ(test::info_value(hopper->step(Vec::Zero(3)).info, "reward_survive"), 3.0);
}

}  // namespace
}  // namespace rlrepro
