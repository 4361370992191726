// Reset (ENV-SPECS.md B0): determinism per seed, the nominal state at reset_noise_scale 0, the
// noise bounds, and that reset() continues with the env's generator.
#include <gtest/gtest.h>

#include <cmath>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

TEST(MujocoReset, NoiseScaleZeroGivesQpos0AndZeroVelocityExactly) {
  for (const char* name : test::kAllMujocoEnvs) {
    SCOPED_TRACE(name);
    auto env = test::make_mujoco(name, test::no_noise());
    env->reset(123);
    const mjModel* m = env->model();
    for (int i = 0; i < m->nq; ++i) EXPECT_EQ(env->data()->qpos[i], m->qpos0[i]) << i;
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(env->data()->qvel[i], 0.0) << i;
  }
}

TEST(MujocoReset, SameSeedSameStateDifferentSeedDifferent) {
  for (const char* name : test::kAllMujocoEnvs) {
    SCOPED_TRACE(name);
    auto a = test::make_mujoco(name);
    auto b = test::make_mujoco(name);
    const Vec oa = a->reset(42);
    const Vec ob = b->reset(42);
    EXPECT_EQ(oa, ob);
    EXPECT_NE(oa, b->reset(43));
    const Vec next = a->reset();  // continues the generator: a new start
    EXPECT_NE(next, oa);
    b->reset(42);
    EXPECT_EQ(b->reset(), next);
  }
}

TEST(MujocoReset, NoiseStaysWithinTheSpecBounds) {
  struct Case { const char* env; double scale; bool normal_velocity; };
  for (const Case c : {Case{"Hopper-v4", 5e-3, false}, Case{"Swimmer-v4", 0.1, false},
                       Case{"Humanoid-v4", 1e-2, false}, Case{"InvertedPendulum-v4", 0.01, false},
                       Case{"HalfCheetah-v4", 0.1, true}}) {
    SCOPED_TRACE(c.env);
    auto env = test::make_mujoco(c.env);
    EXPECT_EQ(env->reset_noise_scale(), c.scale);
    double max_q = 0, max_v = 0;
    for (int s = 0; s < 20; ++s) {
      env->reset(s);
      for (int i = 0; i < env->model()->nq; ++i)
        max_q = std::max(max_q, std::abs(env->data()->qpos[i] - env->model()->qpos0[i]));
      for (int i = 0; i < env->model()->nv; ++i) max_v = std::max(max_v, std::abs(env->data()->qvel[i]));
    }
    EXPECT_LE(max_q, c.scale);
    EXPECT_GT(max_q, 0.5 * c.scale);  // 20+ uniform draws come near the edge
    if (c.normal_velocity)
      EXPECT_GT(max_v, c.scale);  // a normal with sd = scale exceeds 1 sd within a few hundred draws
    else
      EXPECT_LE(max_v, c.scale);
  }
}

TEST(MujocoReset, ResetRunsForwardSoDerivedArraysMatchTheState) {
  auto env = test::make_mujoco("Ant-v4");
  env->reset(7);
  const mjData* d = env->data();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d->xpos[3 * 1 + k], d->qpos[k]);  // torso frame = free joint position
}

TEST(MujocoReset, DerivedArraysAreReadLaggedAfterAStep) {
  // Gymnasium reads xpos etc. as the last mj_step left them (the 4th RK4 stage for Ant): they are
  // close to, but not equal to, a fresh evaluation at the final state.
  auto env = test::make_mujoco("Ant-v4");
  env->reset(7);
  env->step(Vec::Constant(8, 0.5));
  mjData* fresh = mj_makeData(env->model());
  mj_copyData(fresh, env->model(), env->data());
  mj_forward(env->model(), fresh);
  double diff = 0;
  for (int k = 0; k < 3; ++k) diff = std::max(diff, std::abs(fresh->xpos[3 + k] - env->data()->xpos[3 + k]));
  EXPECT_GT(diff, 0.0);
  EXPECT_LT(diff, 0.05);
  mj_deleteData(fresh);
}

}  // namespace
}  // namespace rlrepro
