// Contact forces in observations: cfrc_ext is only filled by mj_rnePostConstraint, which the step
// calls once after the frame-skip loop. Once a body touches the floor its entries are non-zero.
#include <gtest/gtest.h>

#include <algorithm>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

// Steps with zero action until a step ends with the robot touching the floor (geom 0 of the world);
// returns that step's observation, or an empty vector if it never happens within `limit` steps.
Vec observation_at_floor_contact(MujocoEnv& env, int limit) {
  for (int t = 1; t <= limit; ++t) {
    const Vec obs = env.step(Vec::Zero(env.model()->nu)).obs;
    const mjData* d = env.data();
    for (int c = 0; c < d->ncon; ++c)
      if (d->contact[c].geom1 == 0 || d->contact[c].geom2 == 0) return obs;
  }
  return Vec();
}

double max_abs(const Vec& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

TEST(MujocoContact, AntContactForcesAreInTheObservation) {
  auto env = test::make_mujoco("Ant-v4", EnvOptions({{"use_contact_forces", 1.0}, {"reset_noise_scale", 0.0}}));
  env->reset(0);
  const Vec at_reset = env->reset(0);
  EXPECT_EQ(max_abs(at_reset.tail(84)), 0.0);  // no contact computed by mj_forward at reset
  const Vec obs = observation_at_floor_contact(*env, 50);
  ASSERT_EQ(obs.size(), 111);
  const Vec forces = obs.tail(84);
  EXPECT_GT(max_abs(forces), 0.0);
  EXPECT_LE(max_abs(forces), 1.0);  // clipped to contact_force_range
  EXPECT_EQ(max_abs(forces.head(6)), 0.0);  // world body row
  for (int i = 0; i < 84; ++i) EXPECT_EQ(forces[i], std::clamp(env->data()->cfrc_ext[i], -1.0, 1.0));
}

TEST(MujocoContact, HumanoidContactForcesAreInTheObservation) {
  auto env = test::make_mujoco("Humanoid-v4", test::no_noise());
  env->reset(0);
  const Vec obs = observation_at_floor_contact(*env, 60);
  ASSERT_EQ(obs.size(), 376);
  // Layout: qpos[2:] 22, qvel 23, cinert 140, cvel 84, qfrc_actuator 23, cfrc_ext 84.
  const Vec cfrc = obs.tail(84);
  EXPECT_GT(max_abs(cfrc), 0.0);
  for (int i = 0; i < 84; ++i) EXPECT_EQ(cfrc[i], env->data()->cfrc_ext[i]);
  EXPECT_EQ(obs.segment(45, 140), Eigen::Map<const Vec>(env->data()->cinert, 140));
  EXPECT_EQ(obs.segment(185, 84), Eigen::Map<const Vec>(env->data()->cvel, 84));
  EXPECT_EQ(obs.segment(269, 23), Eigen::Map<const Vec>(env->data()->qfrc_actuator, 23));
  EXPECT_EQ(max_abs(obs.segment(45, 10)), 0.0);  // world body rows are zeros
}

}  // namespace
}  // namespace rlrepro
