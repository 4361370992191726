#include "envs/classic/cartpole.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "envs/classic/action_check.hpp"
#include "envs/classic/draw.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

namespace {
using C = CartPoleEnv;

// Gymnasium's Euler step; returns whether the new state is terminal. Shared with the raw bench.
inline bool cartpole_update(C::State& s, int action) {
  auto& [x, x_dot, theta, theta_dot] = s;
  const double force = action == 1 ? C::kForceMag : -C::kForceMag;
  const double costheta = std::cos(theta), sintheta = std::sin(theta);
  const double temp = (force + C::kPoleMassLength * theta_dot * theta_dot * sintheta) / C::kTotalMass;
  const double thetaacc = (C::kGravity * sintheta - costheta * temp) /
                          (C::kHalfLength * (4.0 / 3.0 - C::kMassPole * costheta * costheta / C::kTotalMass));
  const double xacc = temp - C::kPoleMassLength * thetaacc * costheta / C::kTotalMass;
  x = x + C::kTau * x_dot;
  x_dot = x_dot + C::kTau * xacc;
  theta = theta + C::kTau * theta_dot;
  theta_dot = theta_dot + C::kTau * thetaacc;
  return x < -C::kXThreshold || x > C::kXThreshold || theta < -C::kThetaThreshold || theta > C::kThetaThreshold;
}
}  // namespace

CartPoleEnv::CartPoleEnv(const EnvOptions& opts)
    : noise_scale_(opts.get("reset_noise_scale", 1.0)),
      max_steps_(static_cast<int>(opts.get("max_episode_steps", 500))) {
  opts.check_all_used(name_);
  if (!(noise_scale_ >= 0)) fail(name_, ": option reset_noise_scale must be >= 0, got ", noise_scale_);
  if (max_steps_ <= 0) fail(name_, ": option max_episode_steps must be positive");
  const double fmax = std::numeric_limits<float>::max();
  Vec high(4);
  // Gymnasium builds these bounds as float32.
  high << 2 * kXThreshold, fmax, static_cast<float>(2 * kThetaThreshold), fmax;
  obs_space_ = Space::box(-high, high);
  act_space_ = Space::discrete(2);
  reset(0);
}

void CartPoleEnv::build_obs() {
  for (int i = 0; i < 4; ++i) obs_[i] = static_cast<float>(state_[i]);
}

const Vec& CartPoleEnv::reset(uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

const Vec& CartPoleEnv::reset() {
  for (double& v : state_) v = rng_.uniform(-0.05 * noise_scale_, 0.05 * noise_scale_);
  steps_ = 0;
  terminated_ = truncated_ = false;
  build_obs();
  return obs_;
}

StepResult CartPoleEnv::step(const Vec& action) {
  check_episode_running(name_, steps_ + 1, terminated_, truncated_);
  const int a = check_discrete_action(name_, steps_ + 1, action, 2);
  terminated_ = cartpole_update(state_, a);
  ++steps_;
  truncated_ = steps_ >= max_steps_;
  build_obs();
  return {obs_, 1.0, terminated_, truncated_, info_};
}

double CartPoleEnv::bench_raw_steps_per_s(int steps) {
  if (steps <= 0) return -1.0;
  Rng rng(12345);
  std::vector<int> actions(1024);
  for (int& a : actions) a = static_cast<int>(rng.uniform_int(2));
  State s{0.01, 0.0, 0.01, 0.0};
  double total = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (cartpole_update(s, actions[i & 1023])) s = {0.01, 0.0, 0.01, 0.0};
    total += 1.0;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double sink = total + s[0] + s[2];
  (void)sink;
  return steps / std::max(secs, 1e-12);
}

void CartPoleEnv::set_physical_state(const State& s) {
  state_ = s;
  build_obs();
}

Image CartPoleEnv::render(int width, int height) {
  Image img(width, height);
  draw::fill(img, {255, 255, 255});
  const double scale = width / (2 * kXThreshold);
  const double cart_x = state_[0] * scale + width / 2.0, track_y = height * 0.75;
  const double cart_w = 50.0 * width / 600, cart_h = 30.0 * width / 600;
  draw::fill_rect(img, 0, track_y, width, track_y + 1, {0, 0, 0});
  draw::fill_rect(img, cart_x - cart_w / 2, track_y - cart_h / 2, cart_x + cart_w / 2, track_y + cart_h / 2, {0, 0, 0});
  const double pole_len = scale * 2 * kHalfLength, axle_y = track_y - cart_h / 4;
  draw::thick_line(img, cart_x, axle_y, cart_x + pole_len * std::sin(state_[2]), axle_y - pole_len * std::cos(state_[2]),
                   10.0 * width / 600, {202, 152, 101});
  draw::fill_disc(img, cart_x, axle_y, 5.0 * width / 600, {129, 132, 203});
  return img;
}

std::string CartPoleEnv::save_state() const {
  StateWriter w(name_);
  w.put(state_);
  w.put(steps_);
  w.put(terminated_);
  w.put(truncated_);
  w.put_rng(rng_);
  return w.bytes();
}

void CartPoleEnv::load_state(const std::string& bytes) {
  StateReader r(bytes, name_);
  state_ = r.get<State>();
  steps_ = r.get<int>();
  terminated_ = r.get<bool>();
  truncated_ = r.get<bool>();
  r.get_rng(rng_);
  r.expect_end();
  build_obs();
}

}  // namespace rlrepro
