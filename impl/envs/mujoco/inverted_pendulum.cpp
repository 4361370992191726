// InvertedPendulum-v4: ENV-SPECS.md A7, B. Reward 1 per step; terminates when |hinge| > 0.2 rad or
// the observation is not finite.
#include <cmath>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_envs.hpp"

namespace rlrepro {

namespace {

class InvertedPendulumEnv final : public MujocoEnv {
 public:
  explicit InvertedPendulumEnv(const EnvOptions& opts)
      : MujocoEnv({"InvertedPendulum-v4", "inverted_pendulum.xml", 2, false, 0.01, {1, 2.0, 90.0, -5.0, 0.3}}, opts) {
    finish_setup(opts, 4, {"reward_survive"});
  }

 private:
  void before_step() override {}

  void after_step(const Vec& /*action*/, double& reward, bool& terminated) override {
    write_observation();
    reward = 1.0;
    terminated = !obs_.allFinite() || std::abs(obs_[1]) > 0.2;
    set_info(0, reward);
  }

  void write_observation() override {
    obs_ << data_->qpos[0], data_->qpos[1], data_->qvel[0], data_->qvel[1];
  }
};

}  // namespace

std::unique_ptr<Env> make_inverted_pendulum_v4(const EnvOptions& opts) {
  return std::make_unique<InvertedPendulumEnv>(opts);
}

}  // namespace rlrepro
