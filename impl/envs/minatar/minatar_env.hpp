#pragma once
// The MinAtar conventions (Young & Tian 2019; kenjyoung/MinAtar) shared by the games here:
// a 10x10 grid of boolean channels, observed flattened channel-major (index c*100 + y*10 + x,
// y = 0 the top row; observation_space().shape = {C, 10, 10}); MinAtar's action map
// 0 n(oop), 1 l(eft), 2 u(p), 3 r(ight), 4 d(own), 5 f(ire); sticky actions as MinAtar's
// Environment wrapper does them: before every step one uniform draw from the env's generator,
// and with probability sticky_action_prob (0.1) the previous *effective* action replaces the
// chosen one. The previous action starts at 0 when the env is built or reset(seed) is called (a
// seeded MinAtar Environment is a new object) and carries over across reset() as in MinAtar.
// The agent's action space is the game's minimal action set (as MinAtar's *-v1 gym ids), or all
// six actions with option full_action_set = 1.
// Common options: sticky_action_prob (0.1), full_action_set (0), max_episode_steps (per game;
// reported as truncation; MinAtar itself has no limit), reset_noise_scale (per game: 0 makes the
// start state deterministic, any positive value uses the game's own random start).
#include <array>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "envs/classic/state_blob.hpp"
#include "envs/env.hpp"

namespace rlrepro {

class MinAtarEnv : public Env {
 public:
  static constexpr int kSize = 10;
  enum Action { kNoop = 0, kLeft = 1, kUp = 2, kRight = 3, kDown = 4, kFire = 5 };
  struct Channel {
    std::string name;
    std::array<uint8_t, 3> rgb;  // colour in render()
  };

  const std::string& name() const override { return name_; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return act_space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  double dt() const override { return 1.0; }  // one game tick; MinAtar has no physical time
  int max_episode_steps() const override { return max_steps_; }
  int episode_step() const override { return steps_; }
  // Each cell becomes a block of floor(min(W, H) / 10) pixels, channels painted in order (a later
  // channel covers an earlier one in the same cell), black background, centred.
  Image render(int width, int height) override;
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  const std::vector<Channel>& channels() const { return channels_; }
  const std::vector<int>& action_set() const { return action_set_; }
  bool cell(int channel, int y, int x) const { return obs_[channel * kSize * kSize + y * kSize + x] != 0; }
  int last_action() const { return last_action_; }
  // Rebuilds the observation after a test edited the game state directly.
  void refresh_observation() { build_obs(); }

 protected:
  MinAtarEnv(std::string name, std::vector<Channel> channels, std::vector<int> minimal_actions,
             const EnvOptions& opts, int default_max_steps);
  // Call at the end of the derived constructor, after reading the game's own options.
  void finish_construction(const EnvOptions& opts);

  virtual void game_reset() = 0;
  // Applies one MinAtar action (0..5) and returns the reward; sets game_over_ when the game ends.
  virtual double game_act(int action) = 0;
  virtual void draw(Vec& obs) const = 0;  // sets the 1-cells of a zeroed observation
  virtual void save_game(StateWriter& w) const = 0;
  virtual void load_game(StateReader& r) = 0;
  virtual void update_info(StepInfo& /*info*/) const {}
  void set(Vec& obs, int channel, int y, int x) const { obs[channel * kSize * kSize + y * kSize + x] = 1.0; }

  Rng rng_;
  bool game_over_ = false;
  double reset_noise_scale_;
  StepInfo info_;

 private:
  void build_obs();

  std::string name_;
  std::vector<Channel> channels_;
  std::vector<int> action_set_;
  Space obs_space_, act_space_;
  double sticky_prob_;
  int max_steps_;
  int last_action_ = 0;
  int steps_ = 0;
  bool truncated_ = false;
  Vec obs_;
};

}  // namespace rlrepro
