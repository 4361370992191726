#pragma once
// Reward clipping as in the DQN papers: the reward becomes its sign, -1, 0 or +1. The unclipped
// reward is appended to StepInfo as "unclipped_reward".
#include "envs/wrappers/env_wrapper.hpp"

namespace rlrepro {

class ClipReward final : public EnvWrapper {
 public:
  using EnvWrapper::EnvWrapper;
  StepResult step(const Vec& action) override;

 private:
  StepInfo info_;
};

}  // namespace rlrepro
