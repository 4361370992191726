#pragma once
// Hopper-v4 and Walker2d-v4 share one step (ENV-SPECS.md A1, A2): reward = forward + healthy -
// ctrl, the healthy reward paid always or only while healthy (terminate_when_unhealthy), the
// torso's height and angle inside open ranges, and an observation of qpos (x optionally left out)
// followed by qvel clipped to [-10, 10]. They differ in the model, the default ranges and Hopper's
// extra bound on the rest of the state, which each env adds through is_healthy().
#include <string>

#include "envs/mujoco/mujoco_env.hpp"

namespace rlrepro {

struct PlanarWalkerDefaults {
  double z_min, z_max, angle_min, angle_max;
  int observation_dim_without_x;
};

class PlanarWalkerEnv : public MujocoEnv {
 protected:
  PlanarWalkerEnv(MujocoEnvConfig config, const EnvOptions& opts, const PlanarWalkerDefaults& defaults);
  // Called last by the env's constructor, once it has read its own options.
  void finish_walker_setup(const EnvOptions& opts);

  bool torso_healthy() const;  // z and angle strictly inside their ranges; NaN fails
  virtual bool is_healthy() const { return torso_healthy(); }

 private:
  void before_step() override;
  void after_step(const Vec& action, double& reward, bool& terminated) override;
  void write_observation() override;

  double forward_weight_, ctrl_weight_, healthy_reward_;
  bool terminate_, exclude_x_;
  double z_min_, z_max_, angle_min_, angle_max_;
  int observation_dim_without_x_;
  double x_before_ = 0.0;
};

}  // namespace rlrepro
