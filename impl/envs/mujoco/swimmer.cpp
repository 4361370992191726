// Swimmer-v4: ENV-SPECS.md A5, B. Reward = forward - ctrl; never terminates.
#include <cmath>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class SwimmerEnv final : public MujocoEnv {
 public:
  explicit SwimmerEnv(const EnvOptions& opts)
      : MujocoEnv({"Swimmer-v4", "swimmer.xml", 4, false, 0.1, {1, 5.0, 90.0, -80.0, -1.0}}, opts) {
    forward_weight_ = opts.get("forward_reward_weight", 1.0);
    ctrl_weight_ = opts.get("ctrl_cost_weight", 1e-4);
    exclude_xy_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
    finish_setup(opts, exclude_xy_ ? 8 : 10,
                 {"reward_fwd", "reward_ctrl", "x_position", "y_position", "distance_from_origin", "x_velocity",
                  "y_velocity", "forward_reward"});
  }

 private:
  void before_step() override {
    x_before_ = data_->qpos[0];
    y_before_ = data_->qpos[1];
  }

  void after_step(const Vec& action, double& reward, bool& terminated) override {
    const double x = data_->qpos[0], y = data_->qpos[1];
    const double x_velocity = (x - x_before_) / dt(), y_velocity = (y - y_before_) / dt();
    const double forward = forward_weight_ * x_velocity;
    const double ctrl_cost = ctrl_weight_ * action.squaredNorm();
    reward = forward - ctrl_cost;
    terminated = false;
    write_observation();
    set_info(0, forward);
    set_info(1, -ctrl_cost);
    set_info(2, x);
    set_info(3, y);
    set_info(4, std::hypot(x, y));
    set_info(5, x_velocity);
    set_info(6, y_velocity);
    set_info(7, forward);
  }

  void write_observation() override {
    int k = 0;
    for (int i = exclude_xy_ ? 2 : 0; i < model_->nq; ++i) obs_[k++] = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) obs_[k++] = data_->qvel[i];
  }

  double forward_weight_, ctrl_weight_;
  bool exclude_xy_;
  double x_before_ = 0.0, y_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Env> make_swimmer_v4(const EnvOptions& opts) { return std::make_unique<SwimmerEnv>(opts); }

}  // namespace rlrepro
