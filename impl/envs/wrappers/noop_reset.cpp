#include "envs/wrappers/noop_reset.hpp"

#include "core/error.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

NoopReset::NoopReset(std::unique_ptr<Env> inner, int noop_max) : EnvWrapper(std::move(inner)), noop_max_(noop_max) {
  if (noop_max_ < 1) fail("NoopReset on ", name(), ": noop_max must be at least 1, got ", noop_max_);
}

const Vec& NoopReset::run_noops(const Vec& first) {
  last_noops_ = 1 + static_cast<int>(rng_.uniform_int(static_cast<uint64_t>(noop_max_)));
  const Vec noop = noop_action(*inner_);
  const Vec* obs = &first;
  for (int i = 0; i < last_noops_; ++i) {
    const StepResult r = inner_->step(noop);
    obs = &r.obs;
    if (r.terminated || r.truncated) obs = &inner_->reset();
  }
  return *obs;
}

const Vec& NoopReset::reset(uint64_t seed) {
  rng_ = Rng(seed).derive(kStream);
  return run_noops(inner_->reset(seed));
}

const Vec& NoopReset::reset() { return run_noops(inner_->reset()); }

std::string NoopReset::save_own() const {
  StateWriter w("NoopReset");
  w.put_rng(rng_);
  w.put(last_noops_);
  return w.bytes();
}

void NoopReset::load_own(const std::string& bytes) {
  StateReader r(bytes, "NoopReset");
  r.get_rng(rng_);
  last_noops_ = r.get<int>();
  r.expect_end();
}

}  // namespace rlrepro
