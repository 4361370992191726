// Humanoid-v4: ENV-SPECS.md A6, B. Reward = 1.25 * forward (centre of mass from lagged xipos)
// + 5 - 0.1 * sum ctrl^2; strict health bounds on the torso height.
#include <cmath>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class HumanoidEnv final : public MujocoEnv {
 public:
  explicit HumanoidEnv(const EnvOptions& opts)
      : MujocoEnv({"Humanoid-v4", "humanoid.xml", 5, false, 1e-2, {1, 4.0, 90.0, -10.0, 1.0}}, opts) {
    forward_weight_ = opts.get("forward_reward_weight", 1.25);
    ctrl_weight_ = opts.get("ctrl_cost_weight", 0.1);
    healthy_reward_ = opts.get("healthy_reward", 5.0);
    terminate_ = read_flag(opts, name(), "terminate_when_unhealthy", true);
    z_min_ = opts.get("healthy_z_range_min", 1.0);
    z_max_ = opts.get("healthy_z_range_max", 2.0);
    check_range(name(), "healthy_z_range", z_min_, z_max_);
    exclude_xy_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
    total_mass_ = 0.0;
    for (int b = 0; b < model_->nbody; ++b) total_mass_ += model_->body_mass[b];
    const int nb = model_->nbody;
    const int dim = (exclude_xy_ ? 22 : 24) + model_->nv + 10 * nb + 6 * nb + model_->nv + 6 * nb;
    finish_setup(opts, dim,
                 {"reward_linvel", "reward_quadctrl", "reward_alive", "x_position", "y_position",
                  "distance_from_origin", "x_velocity", "y_velocity", "forward_reward"});
  }

 private:
  // Mass-weighted mean of the body centres (xipos, as the last mj_step left it), over all bodies.
  void mass_center(double& x, double& y) const {
    double sx = 0.0, sy = 0.0;
    for (int b = 0; b < model_->nbody; ++b) {
      sx += model_->body_mass[b] * data_->xipos[3 * b];
      sy += model_->body_mass[b] * data_->xipos[3 * b + 1];
    }
    x = sx / total_mass_;
    y = sy / total_mass_;
  }

  bool is_healthy() const { return z_min_ < data_->qpos[2] && data_->qpos[2] < z_max_; }

  void before_step() override { mass_center(x_before_, y_before_); }

  void after_step(const Vec& /*action*/, double& reward, bool& terminated) override {
    double x, y;
    mass_center(x, y);
    const double x_velocity = (x - x_before_) / dt(), y_velocity = (y - y_before_) / dt();
    double ctrl_sq = 0.0;  // Gymnasium's Humanoid charges data.ctrl, which holds the raw action
    for (int i = 0; i < model_->nu; ++i) ctrl_sq += data_->ctrl[i] * data_->ctrl[i];
    const double ctrl_cost = ctrl_weight_ * ctrl_sq;
    const double forward = forward_weight_ * x_velocity;
    const bool healthy = is_healthy();
    const double alive = (healthy || terminate_) ? healthy_reward_ : 0.0;
    reward = (forward + alive) - ctrl_cost;
    terminated = terminate_ && !healthy;
    write_observation();
    set_info(0, forward);
    set_info(1, -ctrl_cost);
    set_info(2, alive);
    set_info(3, x);
    set_info(4, y);
    set_info(5, std::hypot(x, y));
    set_info(6, x_velocity);
    set_info(7, y_velocity);
    set_info(8, forward);
  }

  void write_observation() override {
    int k = 0;
    auto append = [&](const double* src, int n) {
      for (int i = 0; i < n; ++i) obs_[k++] = src[i];
    };
    const int skip = exclude_xy_ ? 2 : 0;
    append(data_->qpos + skip, model_->nq - skip);
    append(data_->qvel, model_->nv);
    append(data_->cinert, 10 * model_->nbody);
    append(data_->cvel, 6 * model_->nbody);
    append(data_->qfrc_actuator, model_->nv);
    append(data_->cfrc_ext, 6 * model_->nbody);
  }

  double forward_weight_, ctrl_weight_, healthy_reward_;
  bool terminate_, exclude_xy_;
  double z_min_, z_max_, total_mass_;
  double x_before_ = 0.0, y_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Env> make_humanoid_v4(const EnvOptions& opts) { return std::make_unique<HumanoidEnv>(opts); }

}  // namespace rlrepro
