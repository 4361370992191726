#include "envs/minatar/minatar_env.hpp"

#include <algorithm>

#include "envs/classic/action_check.hpp"

namespace rlrepro {

MinAtarEnv::MinAtarEnv(std::string name, std::vector<Channel> channels, std::vector<int> minimal_actions,
                       const EnvOptions& opts, int default_max_steps)
    : reset_noise_scale_(opts.get("reset_noise_scale", 1.0)),
      name_(std::move(name)),
      channels_(std::move(channels)),
      sticky_prob_(opts.get("sticky_action_prob", 0.1)),
      max_steps_(static_cast<int>(opts.get("max_episode_steps", default_max_steps))) {
  if (opts.get("full_action_set", 0.0) != 0.0)
    action_set_ = {kNoop, kLeft, kUp, kRight, kDown, kFire};
  else
    action_set_ = std::move(minimal_actions);
  if (!(reset_noise_scale_ >= 0)) fail(name_, ": option reset_noise_scale must be >= 0, got ", reset_noise_scale_);
  if (!(sticky_prob_ >= 0 && sticky_prob_ <= 1))
    fail(name_, ": option sticky_action_prob must lie in [0, 1], got ", sticky_prob_);
  if (max_steps_ <= 0) fail(name_, ": option max_episode_steps must be positive");
  obs_space_ = Space::box({static_cast<int>(channels_.size()), kSize, kSize}, 0.0, 1.0);
  act_space_ = Space::discrete(static_cast<int>(action_set_.size()));
  obs_ = Vec::Zero(obs_space_.flat_dim());
}

void MinAtarEnv::finish_construction(const EnvOptions& opts) {
  opts.check_all_used(name_);
  reset(0);
}

void MinAtarEnv::build_obs() {
  obs_.setZero();
  draw(obs_);
}

const Vec& MinAtarEnv::reset(uint64_t seed) {
  rng_ = Rng(seed);
  last_action_ = 0;
  return reset();
}

const Vec& MinAtarEnv::reset() {
  steps_ = 0;
  truncated_ = false;
  game_over_ = false;
  game_reset();
  update_info(info_);
  build_obs();
  return obs_;
}

StepResult MinAtarEnv::step(const Vec& action) {
  check_episode_running(name_, steps_ + 1, game_over_, truncated_);
  const int index = check_discrete_action(name_, steps_ + 1, action, static_cast<int>(action_set_.size()));
  int a = action_set_[index];
  if (rng_.uniform() < sticky_prob_) a = last_action_;
  last_action_ = a;
  const double reward = game_act(a);
  ++steps_;
  truncated_ = steps_ >= max_steps_;
  update_info(info_);
  build_obs();
  return {obs_, reward, game_over_, truncated_, info_};
}

Image MinAtarEnv::render(int width, int height) {
  Image img(width, height, 0);
  const int px_per_cell = std::max(1, std::min(width, height) / kSize);
  const int x0 = (width - px_per_cell * kSize) / 2, y0 = (height - px_per_cell * kSize) / 2;
  for (size_t c = 0; c < channels_.size(); ++c)
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        if (!cell(static_cast<int>(c), y, x)) continue;
        for (int py = std::max(0, y0 + y * px_per_cell); py < std::min(height, y0 + (y + 1) * px_per_cell); ++py)
          for (int px = std::max(0, x0 + x * px_per_cell); px < std::min(width, x0 + (x + 1) * px_per_cell); ++px) {
            uint8_t* p = img.pixel(px, py);
            p[0] = channels_[c].rgb[0];
            p[1] = channels_[c].rgb[1];
            p[2] = channels_[c].rgb[2];
          }
      }
  return img;
}

std::string MinAtarEnv::save_state() const {
  StateWriter w(name_);
  w.put_rng(rng_);
  w.put(game_over_);
  w.put(last_action_);
  w.put(steps_);
  w.put(truncated_);
  save_game(w);
  return w.bytes();
}

void MinAtarEnv::load_state(const std::string& bytes) {
  StateReader r(bytes, name_);
  r.get_rng(rng_);
  game_over_ = r.get<bool>();
  last_action_ = r.get<int>();
  steps_ = r.get<int>();
  truncated_ = r.get<bool>();
  load_game(r);
  r.expect_end();
  update_info(info_);
  build_obs();
}

}  // namespace rlrepro
