// Hopper-v4: ENV-SPECS.md A1, B. Reward = forward + healthy - ctrl; strict health bounds.
#include <cmath>
#include <limits>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class HopperEnv final : public MujocoEnv {
 public:
  explicit HopperEnv(const EnvOptions& opts)
      : MujocoEnv({"Hopper-v4", "hopper.xml", 4, false, 5e-3, {1, 3.0, 90.0, -10.0, 0.9}}, opts) {
    const double inf = std::numeric_limits<double>::infinity();
    forward_weight_ = opts.get("forward_reward_weight", 1.0);
    ctrl_weight_ = opts.get("ctrl_cost_weight", 1e-3);
    healthy_reward_ = opts.get("healthy_reward", 1.0);
    terminate_ = read_flag(opts, name(), "terminate_when_unhealthy", true);
    state_min_ = opts.get("healthy_state_range_min", -100.0);
    state_max_ = opts.get("healthy_state_range_max", 100.0);
    z_min_ = opts.get("healthy_z_range_min", 0.7);
    z_max_ = opts.get("healthy_z_range_max", inf);
    angle_min_ = opts.get("healthy_angle_range_min", -0.2);
    angle_max_ = opts.get("healthy_angle_range_max", 0.2);
    check_range(name(), "healthy_state_range", state_min_, state_max_);
    check_range(name(), "healthy_z_range", z_min_, z_max_);
    check_range(name(), "healthy_angle_range", angle_min_, angle_max_);
    exclude_x_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
    finish_setup(opts, exclude_x_ ? 11 : 12,
                 {"reward_forward", "reward_ctrl", "reward_survive", "x_position", "x_velocity"});
  }

  bool is_healthy() const {
    const double* q = data_->qpos;
    const double* v = data_->qvel;
    auto in_state_range = [&](double x) { return state_min_ < x && x < state_max_; };  // NaN fails
    for (int i = 2; i < model_->nq; ++i)
      if (!in_state_range(q[i])) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!in_state_range(v[i])) return false;
    return z_min_ < q[1] && q[1] < z_max_ && angle_min_ < q[2] && q[2] < angle_max_;
  }

 private:
  void before_step() override { x_before_ = data_->qpos[0]; }

  void after_step(const Vec& action, double& reward, bool& terminated) override {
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

  void write_observation() override {
    int k = 0;
    for (int i = exclude_x_ ? 1 : 0; i < model_->nq; ++i) obs_[k++] = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) obs_[k++] = clip_keep_nan(data_->qvel[i], -10.0, 10.0);
  }

  double forward_weight_, ctrl_weight_, healthy_reward_;
  bool terminate_, exclude_x_;
  double state_min_, state_max_, z_min_, z_max_, angle_min_, angle_max_;
  double x_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Env> make_hopper_v4(const EnvOptions& opts) { return std::make_unique<HopperEnv>(opts); }

}  // namespace rlrepro
