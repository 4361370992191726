#pragma once
// The learners act in [-1, 1]^|A| (tanh policies, clipped noise); the env's Box may be any finite
// box. a_env = offset + scale * a_unit with scale = (high - low) / 2, offset = (high + low) / 2, the
// mapping Stable-Baselines3 applies (scale_action / unscale_action). Replay stores unit actions, so
// random start actions drawn in env units are mapped back before they are stored.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "envs/env.hpp"

namespace rlrepro::algos {

class ActionScaling {
 public:
  ActionScaling() = default;
  explicit ActionScaling(const Space& action_space) {
    if (action_space.is_discrete()) fail("ActionScaling: the action space is discrete; this learner needs a Box");
    const int d = action_space.flat_dim();
    scale_.resize(d);
    offset_.resize(d);
    for (int i = 0; i < d; ++i) {
      const double lo = action_space.low[i], hi = action_space.high[i];
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
        fail("ActionScaling: action bound ", i, " is [", lo, ", ", hi, "]; need a finite box with low < high");
      scale_[i] = (hi - lo) / 2;
      offset_[i] = (hi + lo) / 2;
    }
  }
  int dim() const { return static_cast<int>(scale_.size()); }
  template <typename Derived>
  void to_env(const Eigen::MatrixBase<Derived>& unit, Vec& env_action) const {
    env_action.resize(dim());
    for (int i = 0; i < dim(); ++i) env_action[i] = offset_[i] + scale_[i] * static_cast<double>(unit(i));
  }
  // Clamped to [-1, 1]: rounding in to_env/from_env must not push a bound action outside the box.
  void to_unit(const Vec& env_action, Vec& unit) const {
    unit.resize(dim());
    for (int i = 0; i < dim(); ++i) unit[i] = std::clamp((env_action[i] - offset_[i]) / scale_[i], -1.0, 1.0);
  }

 private:
  Vec scale_, offset_;
};

}  // namespace rlrepro::algos
