#pragma once
// Random no-op starts (DQN, Mnih et al. 2015): after each inner reset, a number of no-op steps
// drawn uniformly from 1..noop_max (30) is taken, as OpenAI Baselines' NoopResetEnv does; if the
// episode ends during them the inner env is reset again and the remaining no-ops continue. The
// no-op is action 0 for discrete envs (MinAtar's "n"), the zero vector otherwise. The count comes
// from the wrapper's own generator, Rng(seed).derive(kStream), reseeded by reset(seed).
#include "core/rng.hpp"
#include "envs/wrappers/env_wrapper.hpp"

namespace rlrepro {

class NoopReset final : public EnvWrapper {
 public:
  static constexpr uint64_t kStream = 0x4E00B;
  NoopReset(std::unique_ptr<Env> inner, int noop_max = 30);

  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  int last_noop_count() const { return last_noops_; }

 private:
  const Vec& run_noops(const Vec& first);
  std::string save_own() const override;
  void load_own(const std::string& bytes) override;

  int noop_max_;
  Rng rng_;
  int last_noops_ = 0;
};

}  // namespace rlrepro
