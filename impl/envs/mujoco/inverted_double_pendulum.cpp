// InvertedDoublePendulum-v4: ENV-SPECS.md A8, B. Reward 10 - distance penalty - velocity penalty,
// from the tip site (site_xpos, lagged); terminates when the tip is at height <= 1.
#include <cmath>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class InvertedDoublePendulumEnv final : public MujocoEnv {
 public:
  explicit InvertedDoublePendulumEnv(const EnvOptions& opts)
      : MujocoEnv({"InvertedDoublePendulum-v4", "inverted_double_pendulum.xml", 5, true, 0.1, {1, 3.5, 90.0, -5.0, 0.6}},
                  opts) {
    finish_setup(opts, 11, {"reward_survive", "distance_penalty", "velocity_penalty"});
  }

 private:
  void before_step() override {}

  void after_step(const Vec& /*action*/, double& reward, bool& terminated) override {
    write_observation();
    const double x = data_->site_xpos[0], z = data_->site_xpos[2];
    const double distance_penalty = 0.01 * x * x + (z - 2) * (z - 2);
    const double v1 = data_->qvel[1], v2 = data_->qvel[2];
    const double velocity_penalty = 1e-3 * v1 * v1 + 5e-3 * v2 * v2;
    const double alive = 10.0;
    reward = alive - distance_penalty - velocity_penalty;
    terminated = z <= 1.0;
    set_info(0, alive);
    set_info(1, -distance_penalty);
    set_info(2, -velocity_penalty);
  }

  void write_observation() override {
    const double* q = data_->qpos;
    int k = 0;
    obs_[k++] = q[0];
    obs_[k++] = std::sin(q[1]);
    obs_[k++] = std::sin(q[2]);
    obs_[k++] = std::cos(q[1]);
    obs_[k++] = std::cos(q[2]);
    for (int i = 0; i < 3; ++i) obs_[k++] = clip_keep_nan(data_->qvel[i], -10.0, 10.0);
    for (int i = 0; i < 3; ++i) obs_[k++] = clip_keep_nan(data_->qfrc_constraint[i], -10.0, 10.0);
  }
};

}  // namespace

std::unique_ptr<Env> make_inverted_double_pendulum_v4(const EnvOptions& opts) {
  return std::make_unique<InvertedDoublePendulumEnv>(opts);
}

}  // namespace rlrepro
