#pragma once
// End of episode on life loss (the DQN papers' training trick): a step on which the inner env's
// StepInfo "lives" drops reports terminated = true, although the game goes on. The next reset()
// then continues the same game (returns the current observation, inner env untouched; MinAtar
// games serve the ball again by themselves, so no no-op step is taken); only when the game
// really ended (inner terminated or truncated), or on reset(seed), is the inner env reset.
// The inner env must report "lives"; an env without it is an error naming it at the first step.
// StepInfo gains "life_lost" (0/1). episode_step() stays the inner game's step count.
#include "envs/wrappers/env_wrapper.hpp"

namespace rlrepro {

class EpisodicLife final : public EnvWrapper {
 public:
  using EnvWrapper::EnvWrapper;

  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  bool game_over() const { return game_over_; }

 private:
  std::string save_own() const override;
  void load_own(const std::string& bytes) override;

  double lives_ = -1;  // unknown until the first step after a real reset
  bool game_over_ = true;
  Vec last_obs_;
  StepInfo info_;
};

}  // namespace rlrepro
