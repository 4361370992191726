#include "envs/mujoco/planar_walker.hpp"

#include <utility>

namespace rlrepro {

PlanarWalkerEnv::PlanarWalkerEnv(MujocoEnvConfig config, const EnvOptions& opts, const PlanarWalkerDefaults& d)
    : MujocoEnv(std::move(config), opts), observation_dim_without_x_(d.observation_dim_without_x) {
  forward_weight_ = opts.get("forward_reward_weight", 1.0);
  ctrl_weight_ = opts.get("ctrl_cost_weight", 1e-3);
  healthy_reward_ = opts.get("healthy_reward", 1.0);
  terminate_ = read_flag(opts, name(), "terminate_when_unhealthy", true);
  z_min_ = opts.get("healthy_z_range_min", d.z_min);
  z_max_ = opts.get("healthy_z_range_max", d.z_max);
  angle_min_ = opts.get("healthy_angle_range_min", d.angle_min);
  angle_max_ = opts.get("healthy_angle_range_max", d.angle_max);
  check_range(name(), "healthy_z_range", z_min_, z_max_);
  check_range(name(), "healthy_angle_range", angle_min_, angle_max_);
  exclude_x_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
}

void PlanarWalkerEnv::finish_walker_setup(const EnvOptions& opts) {
  finish_setup(opts, observation_dim_without_x_ + (exclude_x_ ? 0 : 1),
               {"reward_forward", "reward_ctrl", "reward_survive", "x_position", "x_velocity"});
}

bool PlanarWalkerEnv::torso_healthy() const {
  const double z = data_->qpos[1], angle = data_->qpos[2];
  return z_min_ < z && z < z_max_ && angle_min_ < angle && angle < angle_max_;
}

void PlanarWalkerEnv::before_step() { x_before_ = data_->qpos[0]; }

void PlanarWalkerEnv::after_step(const Vec& action, double& reward, bool& terminated) {
  const double x_after = data_->qpos[0];
  const double x_velocity = (x_after - x_before_) / dt();
  const double ctrl_cost = ctrl_weight_ * action.squaredNorm();
  const double forward = forward_weight_ * x_velocity;
  const bool healthy = is_healthy();
  const double survive = (healthy || terminate_) ? healthy_reward_ : 0.0;
  reward = (forward + survive) - ctrl_cost;
  terminated = terminate_ && !healthy;
  write_observation();
  set_info(0, forward);
  set_info(1, -ctrl_cost);
  set_info(2, survive);
  set_info(3, x_after);
  set_info(4, x_velocity);
}

void PlanarWalkerEnv::write_observation() {
  int k = 0;
  for (int i = exclude_x_ ? 1 : 0; i < model_->nq; ++i) obs_[k++] = data_->qpos[i];
  for (int i = 0; i < model_->nv; ++i) obs_[k++] = clip_keep_nan(data_->qvel[i], -10.0, 10.0);
}

}  // namespace rlrepro
