// HalfCheetah-v4: ENV-SPECS.md A3, B. Reward = forward - ctrl; never terminates.
#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class HalfCheetahEnv final : public MujocoEnv {
 public:
  explicit HalfCheetahEnv(const EnvOptions& opts)
      : MujocoEnv({"HalfCheetah-v4", "half_cheetah.xml", 5, true, 0.1, {1, 3.0, 90.0, -15.0, -1.0}}, opts) {
    forward_weight_ = opts.get("forward_reward_weight", 1.0);
    ctrl_weight_ = opts.get("ctrl_cost_weight", 0.1);
    exclude_x_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
    finish_setup(opts, exclude_x_ ? 17 : 18, {"x_position", "x_velocity", "reward_run", "reward_ctrl"});
  }

 private:
  void before_step() override { x_before_ = data_->qpos[0]; }

  void after_step(const Vec& action, double& reward, bool& terminated) override {
    const double x_after = data_->qpos[0];
    const double x_velocity = (x_after - x_before_) / dt();
    const double ctrl_cost = ctrl_weight_ * action.squaredNorm();
    const double forward = forward_weight_ * x_velocity;
    reward = forward - ctrl_cost;
    terminated = false;
    write_observation();
    set_info(0, x_after);
    set_info(1, x_velocity);
    set_info(2, forward);
    set_info(3, -ctrl_cost);
  }

  void write_observation() override {
    int k = 0;
    for (int i = exclude_x_ ? 1 : 0; i < model_->nq; ++i) obs_[k++] = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) obs_[k++] = data_->qvel[i];
  }

  double forward_weight_, ctrl_weight_;
  bool exclude_x_;
  double x_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Env> make_half_cheetah_v4(const EnvOptions& opts) { return std::make_unique<HalfCheetahEnv>(opts); }

}  // namespace rlrepro
