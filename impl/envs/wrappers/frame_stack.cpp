#include "envs/wrappers/frame_stack.hpp"

#include "core/error.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

FrameStack::FrameStack(std::unique_ptr<Env> inner, int k) : EnvWrapper(std::move(inner)), k_(k) {
  const Space& s = inner_->observation_space();
  if (k_ < 1) fail("FrameStack on ", name(), ": k must be at least 1, got ", k_);
  if (s.is_discrete()) fail("FrameStack on ", name(), ": needs a Box observation space");
  n_ = s.flat_dim();
  space_ = s;
  space_.low = s.low.replicate(k_, 1);
  space_.high = s.high.replicate(k_, 1);
  if (s.shape.size() == 1) space_.shape = {n_ * k_};
  else space_.shape[0] = s.shape[0] * k_;
  stacked_ = Vec::Zero(static_cast<Eigen::Index>(n_) * k_);
}

void FrameStack::fill_with(const Vec& obs) {
  for (int i = 0; i < k_; ++i) stacked_.segment(static_cast<Eigen::Index>(i) * n_, n_) = obs;
}

void FrameStack::push(const Vec& obs) {
  const Eigen::Index shift = static_cast<Eigen::Index>(k_ - 1) * n_;
  // Slide left by one frame (overlapping ranges, so copy front to back).
  for (Eigen::Index i = 0; i < shift; ++i) stacked_[i] = stacked_[i + n_];
  stacked_.segment(shift, n_) = obs;
}

const Vec& FrameStack::reset(uint64_t seed) {
  fill_with(inner_->reset(seed));
  return stacked_;
}

const Vec& FrameStack::reset() {
  fill_with(inner_->reset());
  return stacked_;
}

StepResult FrameStack::step(const Vec& action) {
  const StepResult r = inner_->step(action);
  push(r.obs);
  return {stacked_, r.reward, r.terminated, r.truncated, r.info};
}

std::string FrameStack::save_own() const {
  StateWriter w("FrameStack");
  w.put_vector(std::vector<double>(stacked_.data(), stacked_.data() + stacked_.size()));
  return w.bytes();
}

void FrameStack::load_own(const std::string& bytes) {
  StateReader r(bytes, "FrameStack");
  const auto v = r.get_vector<double>();
  r.expect_end();
  if (static_cast<Eigen::Index>(v.size()) != stacked_.size())
    fail("FrameStack on ", name(), ": saved stack has ", v.size(), " entries, expected ", stacked_.size());
  stacked_ = Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace rlrepro
