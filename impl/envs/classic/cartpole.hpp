#pragma once
// CartPole-v1 exactly as Gymnasium's classic_control/cartpole.py: Discrete(2) (0 pushes left,
// 1 right, force 10 N), explicit Euler with tau = 0.02 ("euler" integrator: positions move with
// the pre-step velocities), terminated when x < -2.4 or x > 2.4 or theta < -12 deg or
// theta > 12 deg (strict), reward +1 on every step including the terminating one, truncated at
// 500 steps. Observation (x, x_dot, theta, theta_dot) rounded through float32 as Gymnasium
// returns it. Reset: each state entry ~ U(-0.05 s, 0.05 s), s = reset_noise_scale (1 = Gymnasium).
// Options: reset_noise_scale (1), max_episode_steps (500).
#include <array>

#include "core/rng.hpp"
#include "envs/env.hpp"

namespace rlrepro {

class CartPoleEnv final : public Env {
 public:
  static constexpr double kGravity = 9.8, kMassCart = 1.0, kMassPole = 0.1, kTotalMass = kMassCart + kMassPole;
  static constexpr double kHalfLength = 0.5, kPoleMassLength = kMassPole * kHalfLength, kForceMag = 10.0;
  static constexpr double kTau = 0.02, kXThreshold = 2.4;
  static constexpr double kThetaThreshold = 12 * 2 * M_PI / 360;
  using State = std::array<double, 4>;  // x, x_dot, theta, theta_dot

  explicit CartPoleEnv(const EnvOptions& opts = {});

  const std::string& name() const override { return name_; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return act_space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  double dt() const override { return kTau; }
  int max_episode_steps() const override { return max_steps_; }
  int episode_step() const override { return steps_; }
  Image render(int width, int height) override;
  double bench_raw_steps_per_s(int steps) override;
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  const State& physical_state() const { return state_; }
  void set_physical_state(const State& s);

 private:
  void build_obs();

  std::string name_ = "CartPole-v1";
  Space obs_space_, act_space_;
  double noise_scale_;
  int max_steps_;
  Rng rng_;
  State state_{};
  int steps_ = 0;
  bool terminated_ = false, truncated_ = false;
  Vec obs_ = Vec::Zero(4);
  StepInfo info_;
};

}  // namespace rlrepro
