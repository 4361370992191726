// Ant-v4: ENV-SPECS.md A4, B. Reward = forward (torso xpos, lagged) + healthy - ctrl [- contact];
// inclusive health bounds.
#include <cmath>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

constexpr int kTorso = 1;

class AntEnv final : public MujocoEnv {
 public:
  explicit AntEnv(const EnvOptions& opts)
      : MujocoEnv({"Ant-v4", "ant.xml", 5, true, 0.1, {1, 3.5, 90.0, -30.0, -1.0}}, opts) {
    ctrl_weight_ = opts.get("ctrl_cost_weight", 0.5);
    use_contact_forces_ = read_flag(opts, name(), "use_contact_forces", false);
    contact_weight_ = opts.get("contact_cost_weight", 5e-4);
    healthy_reward_ = opts.get("healthy_reward", 1.0);
    terminate_ = read_flag(opts, name(), "terminate_when_unhealthy", true);
    z_min_ = opts.get("healthy_z_range_min", 0.2);
    z_max_ = opts.get("healthy_z_range_max", 1.0);
    force_min_ = opts.get("contact_force_range_min", -1.0);
    force_max_ = opts.get("contact_force_range_max", 1.0);
    check_range(name(), "healthy_z_range", z_min_, z_max_);
    check_range(name(), "contact_force_range", force_min_, force_max_);
    exclude_xy_ = read_flag(opts, name(), "exclude_current_positions_from_observation", true);
    const int dim = (exclude_xy_ ? 13 : 15) + 14 + (use_contact_forces_ ? 6 * model_->nbody : 0);
    std::vector<std::string> info = {"reward_forward", "reward_ctrl",          "reward_survive",
                                     "x_position",     "y_position",           "distance_from_origin",
                                     "x_velocity",     "y_velocity",           "forward_reward"};
    if (use_contact_forces_) info.push_back("reward_contact");
    finish_setup(opts, dim, info);
  }

 private:
  bool is_healthy() const {
    for (int i = 0; i < model_->nq; ++i)
      if (!std::isfinite(data_->qpos[i])) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!std::isfinite(data_->qvel[i])) return false;
    const double z = data_->qpos[2];
    return z_min_ <= z && z <= z_max_;
  }

  double clipped_force(int i) const { return clip_keep_nan(data_->cfrc_ext[i], force_min_, force_max_); }

  void before_step() override {
    x_before_ = data_->xpos[3 * kTorso];
    y_before_ = data_->xpos[3 * kTorso + 1];
  }

  void after_step(const Vec& action, double& reward, bool& terminated) override {
    const double x = data_->xpos[3 * kTorso], y = data_->xpos[3 * kTorso + 1];
    const double x_velocity = (x - x_before_) / dt(), y_velocity = (y - y_before_) / dt();
    const double forward = x_velocity;
    const bool healthy = is_healthy();
    const double survive = (healthy || terminate_) ? healthy_reward_ : 0.0;
    const double ctrl_cost = ctrl_weight_ * action.squaredNorm();
    double costs = ctrl_cost;
    double contact_cost = 0.0;
    if (use_contact_forces_) {
      double sum = 0.0;
      for (int i = 0; i < 6 * model_->nbody; ++i) sum += clipped_force(i) * clipped_force(i);
      contact_cost = contact_weight_ * sum;
      costs += contact_cost;
    }
    reward = (forward + survive) - costs;
    terminated = terminate_ && !healthy;
    write_observation();
    set_info(0, forward);
    set_info(1, -ctrl_cost);  // Gymnasium v4 overwrites this with -contact_cost; kept separate here
    set_info(2, survive);
    set_info(3, x);
    set_info(4, y);
    set_info(5, std::hypot(x, y));
    set_info(6, x_velocity);
    set_info(7, y_velocity);
    set_info(8, forward);
    if (use_contact_forces_) set_info(9, -contact_cost);
  }

  void write_observation() override {
    int k = 0;
    for (int i = exclude_xy_ ? 2 : 0; i < model_->nq; ++i) obs_[k++] = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) obs_[k++] = data_->qvel[i];
    if (use_contact_forces_)
      for (int i = 0; i < 6 * model_->nbody; ++i) obs_[k++] = clipped_force(i);
  }

  double ctrl_weight_, contact_weight_, healthy_reward_;
  bool use_contact_forces_, terminate_, exclude_xy_;
  double z_min_, z_max_, force_min_, force_max_;
  double x_before_ = 0.0, y_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Env> make_ant_v4(const EnvOptions& opts) { return std::make_unique<AntEnv>(opts); }

}  // namespace rlrepro
