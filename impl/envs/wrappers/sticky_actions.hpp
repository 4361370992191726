#pragma once
// Sticky actions (Machado et al. 2018; MinAtar's Environment wrapper): before every step one
// uniform draw, and with probability p the previous action is sent to the inner env instead of
// the chosen one. The first step after a reset always uses the chosen action (there is no
// previous one). The wrapper's generator is Rng(seed).derive(kStream), reseeded by reset(seed).
// The chosen action is validated by the wrapper too, so a bad action is an error even when it
// would have been replaced. (The MinAtar games here have this built in, as MinAtar does; use
// this wrapper for the others.)
#include "core/rng.hpp"
#include "envs/wrappers/env_wrapper.hpp"

namespace rlrepro {

class StickyActions final : public EnvWrapper {
 public:
  static constexpr uint64_t kStream = 0x571C4A;
  StickyActions(std::unique_ptr<Env> inner, double p);

  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;

 private:
  std::string save_own() const override;
  void load_own(const std::string& bytes) override;

  double p_;
  Rng rng_;
  bool has_previous_ = false;
  Vec previous_;
};

}  // namespace rlrepro
