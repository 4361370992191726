#pragma once
// Pendulum-v1 exactly as Gymnasium's classic_control/pendulum.py: state (theta, theta_dot) with
// theta = 0 upright; the torque is clipped to [-2, 2]; the cost uses the pre-step state,
// angle_normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2; semi-implicit Euler with dt = 0.05 and
// theta_dot clipped to [-8, 8] before it moves theta; observation (cos theta, sin theta,
// theta_dot) rounded through float32 as Gymnasium returns it (the internal state stays double).
// Reset: theta ~ U(-pi s, pi s), theta_dot ~ U(-s, s) with s = reset_noise_scale (1 = Gymnasium).
// Options: g (10), reset_noise_scale (1), max_episode_steps (200).
#include "core/rng.hpp"
#include "envs/env.hpp"

namespace rlrepro {

// Gymnasium's angle_normalize: ((x + pi) mod 2 pi) - pi with Python's floored modulo.
double angle_normalize(double x);

class PendulumEnv final : public Env {
 public:
  static constexpr double kMaxSpeed = 8.0, kMaxTorque = 2.0, kDt = 0.05, kMass = 1.0, kLength = 1.0;

  explicit PendulumEnv(const EnvOptions& opts = {});

  const std::string& name() const override { return name_; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return act_space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  double dt() const override { return kDt; }
  int max_episode_steps() const override { return max_steps_; }
  int episode_step() const override { return steps_; }
  Image render(int width, int height) override;
  double bench_raw_steps_per_s(int steps) override;
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  double theta() const { return theta_; }
  double theta_dot() const { return theta_dot_; }
  // Puts the pendulum in a hand-built state (tests); the episode counter is left as it is.
  void set_physical_state(double theta, double theta_dot);

 private:
  void build_obs();

  std::string name_ = "Pendulum-v1";
  Space obs_space_, act_space_;
  double g_, noise_scale_;
  int max_steps_;
  Rng rng_;
  double theta_ = 0, theta_dot_ = 0;
  int steps_ = 0;
  bool terminated_ = false, truncated_ = false;
  double last_u_ = 0;
  Vec obs_ = Vec::Zero(3);
  StepInfo info_;
};

}  // namespace rlrepro
