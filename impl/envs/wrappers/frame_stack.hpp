#pragma once
// Frame stacking: the observation is the last k inner observations concatenated, OLDEST FIRST
// (entries [0, n) are the frame k-1 steps ago, [(k-1) n, k n) the current one). For an image
// space of shape (C, H, W) the stacked shape is (k C, H, W): the frames are stacked along the
// channel axis, oldest first, each frame keeping its own channel order. After a reset all k
// slots hold the reset observation (as Gymnasium's FrameStack and the DQN papers do).
// Default k = 4.
#include <vector>

#include "envs/wrappers/env_wrapper.hpp"

namespace rlrepro {

class FrameStack final : public EnvWrapper {
 public:
  FrameStack(std::unique_ptr<Env> inner, int k = 4);

  const Space& observation_space() const override { return space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  int stack_size() const { return k_; }

 private:
  void fill_with(const Vec& obs);
  void push(const Vec& obs);
  std::string save_own() const override;
  void load_own(const std::string& bytes) override;

  int k_, n_;
  Space space_;
  Vec stacked_;
};

}  // namespace rlrepro
