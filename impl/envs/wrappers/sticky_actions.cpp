#include "envs/wrappers/sticky_actions.hpp"

#include <vector>

#include "core/error.hpp"
#include "envs/classic/action_check.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

StickyActions::StickyActions(std::unique_ptr<Env> inner, double p) : EnvWrapper(std::move(inner)), p_(p) {
  if (!(p_ >= 0 && p_ <= 1)) fail("StickyActions on ", name(), ": p must lie in [0, 1], got ", p_);
}

const Vec& StickyActions::reset(uint64_t seed) {
  rng_ = Rng(seed).derive(kStream);
  has_previous_ = false;
  return inner_->reset(seed);
}

const Vec& StickyActions::reset() {
  has_previous_ = false;
  return inner_->reset();
}

StepResult StickyActions::step(const Vec& action) {
  const Space& a = inner_->action_space();
  const int step = inner_->episode_step() + 1;
  if (a.is_discrete()) check_discrete_action(name(), step, action, a.n);
  else check_box_action(name(), step, action, a.flat_dim());
  const bool stick = rng_.uniform() < p_;
  if (!(stick && has_previous_)) previous_ = action;
  has_previous_ = true;
  return inner_->step(previous_);
}

std::string StickyActions::save_own() const {
  StateWriter w("StickyActions");
  w.put_rng(rng_);
  w.put(has_previous_);
  w.put_vector(std::vector<double>(previous_.data(), previous_.data() + previous_.size()));
  return w.bytes();
}

void StickyActions::load_own(const std::string& bytes) {
  StateReader r(bytes, "StickyActions");
  r.get_rng(rng_);
  has_previous_ = r.get<bool>();
  const auto v = r.get_vector<double>();
  r.expect_end();
  previous_ = Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace rlrepro
