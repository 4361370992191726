#include "envs/classic/pendulum.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "envs/classic/action_check.hpp"
#include "envs/classic/draw.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

double angle_normalize(double x) {
  double r = std::fmod(x + M_PI, 2 * M_PI);
  if (r != 0 && r < 0) r += 2 * M_PI;
  return r - M_PI;
}

namespace {
// One step of Gymnasium's dynamics on (theta, theta_dot); returns the cost of the pre-step state.
// Shared by step() and the raw benchmark so that both time the same arithmetic.
inline double pendulum_update(double& th, double& thdot, double u, double g) {
  using P = PendulumEnv;
  u = std::clamp(u, -P::kMaxTorque, P::kMaxTorque);
  const double an = angle_normalize(th);
  const double cost = an * an + 0.1 * thdot * thdot + 0.001 * (u * u);
  double newthdot = thdot + (3 * g / (2 * P::kLength) * std::sin(th) + 3.0 / (P::kMass * P::kLength * P::kLength) * u) * P::kDt;
  newthdot = std::clamp(newthdot, -P::kMaxSpeed, P::kMaxSpeed);
  th = th + newthdot * P::kDt;
  thdot = newthdot;
  return cost;
}
}  // namespace

PendulumEnv::PendulumEnv(const EnvOptions& opts)
    : g_(opts.get("g", 10.0)),
      noise_scale_(opts.get("reset_noise_scale", 1.0)),
      max_steps_(static_cast<int>(opts.get("max_episode_steps", 200))) {
  opts.check_all_used(name_);
  if (!(noise_scale_ >= 0)) fail(name_, ": option reset_noise_scale must be >= 0, got ", noise_scale_);
  if (max_steps_ <= 0) fail(name_, ": option max_episode_steps must be positive");
  Vec high(3);
  high << 1.0, 1.0, kMaxSpeed;
  obs_space_ = Space::box(-high, high);
  act_space_ = Space::box(Vec::Constant(1, -kMaxTorque), Vec::Constant(1, kMaxTorque));
  info_ = {{"reward_angle", 0.0}, {"reward_velocity", 0.0}, {"reward_torque", 0.0}};
  reset(0);
}

void PendulumEnv::build_obs() {
  obs_[0] = static_cast<float>(std::cos(theta_));
  obs_[1] = static_cast<float>(std::sin(theta_));
  obs_[2] = static_cast<float>(theta_dot_);
}

const Vec& PendulumEnv::reset(uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

const Vec& PendulumEnv::reset() {
  theta_ = rng_.uniform(-M_PI * noise_scale_, M_PI * noise_scale_);
  theta_dot_ = rng_.uniform(-noise_scale_, noise_scale_);
  steps_ = 0;
  terminated_ = truncated_ = false;
  last_u_ = 0;
  build_obs();
  return obs_;
}

StepResult PendulumEnv::step(const Vec& action) {
  check_episode_running(name_, steps_ + 1, terminated_, truncated_);
  check_box_action(name_, steps_ + 1, action, 1);
  const double u = std::clamp(action[0], -kMaxTorque, kMaxTorque);
  const double an = angle_normalize(theta_);
  info_[0].second = -(an * an);
  info_[1].second = -(0.1 * theta_dot_ * theta_dot_);
  info_[2].second = -(0.001 * (u * u));
  const double cost = pendulum_update(theta_, theta_dot_, u, g_);
  last_u_ = u;
  ++steps_;
  truncated_ = steps_ >= max_steps_;
  build_obs();
  return {obs_, -cost, false, truncated_, info_};
}

double PendulumEnv::bench_raw_steps_per_s(int steps) {
  if (steps <= 0) return -1.0;
  Rng rng(12345);
  std::vector<double> actions(1024);
  for (double& a : actions) a = rng.uniform(-kMaxTorque, kMaxTorque);
  double th = 0.5, thdot = 0.0, total = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    // Restarting every 200 steps mirrors the env's episodes without a reset's cost dominating.
    if (i % 200 == 0) th = 0.5, thdot = 0.0;
    total += pendulum_update(th, thdot, actions[i & 1023], g_);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double sink = total + th + thdot;  // keeps the loop from being optimised away
  (void)sink;
  return steps / std::max(secs, 1e-12);
}

void PendulumEnv::set_physical_state(double theta, double theta_dot) {
  theta_ = theta;
  theta_dot_ = theta_dot;
  build_obs();
}

Image PendulumEnv::render(int width, int height) {
  Image img(width, height);
  draw::fill(img, {255, 255, 255});
  const double cx = width / 2.0, cy = height / 2.0, scale = std::min(width, height) / 4.4;
  // theta = 0 points up; positive theta turns counter-clockwise (Gymnasium's frame).
  const double ex = cx - scale * std::sin(theta_), ey = cy - scale * std::cos(theta_);
  draw::thick_line(img, cx, cy, ex, ey, 0.2 * scale, {204, 77, 77});
  draw::fill_disc(img, ex, ey, 0.1 * scale, {204, 77, 77});
  draw::fill_disc(img, cx, cy, 0.05 * scale, {0, 0, 0});
  // Torque bar along the bottom: length and side show the last applied torque.
  draw::fill_rect(img, cx, height - 0.06 * height, cx + last_u_ / kMaxTorque * 0.4 * width, height - 0.03 * height,
                  {60, 60, 200});
  return img;
}

std::string PendulumEnv::save_state() const {
  StateWriter w(name_);
  w.put(theta_);
  w.put(theta_dot_);
  w.put(steps_);
  w.put(terminated_);
  w.put(truncated_);
  w.put(last_u_);
  w.put_rng(rng_);
  return w.bytes();
}

void PendulumEnv::load_state(const std::string& bytes) {
  StateReader r(bytes, name_);
  theta_ = r.get<double>();
  theta_dot_ = r.get<double>();
  steps_ = r.get<int>();
  terminated_ = r.get<bool>();
  truncated_ = r.get<bool>();
  last_u_ = r.get<double>();
  r.get_rng(rng_);
  r.expect_end();
  build_obs();
}

}  // namespace rlrepro
