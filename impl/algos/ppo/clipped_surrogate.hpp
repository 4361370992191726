#pragma once
// PPO's clipped surrogate for one sample (Schulman et al. 2017, eq. 7):
//   J(r) = min(r A, clip(r, 1 - eps, 1 + eps) A),  r = pi(a|s) / pi_old(a|s),
// and its derivative in r as autograd computes it for torch.min(r A, clamp(r) A): A where the
// unclipped term is the minimum or the two agree (inside the range), 0 where the clipped term is
// strictly smaller, i.e. where r has left the range in the direction the advantage rewards
// (A > 0 and r > 1 + eps, or A < 0 and r < 1 - eps). Outside the range in the other direction the
// unclipped term is the smaller one and the gradient pulls r back.
#include <algorithm>

namespace rlrepro::algos {

template <typename T>
struct SurrogateValue {
  T objective;  // J(r)
  T d_ratio;    // dJ/dr
  bool clipped; // the clipped term was selected (the gradient is 0)
};

template <typename T>
SurrogateValue<T> clipped_surrogate(T ratio, T advantage, T clip_range) {
  const T clamped = std::clamp(ratio, T(1) - clip_range, T(1) + clip_range);
  const T unclipped_term = ratio * advantage;
  const T clipped_term = clamped * advantage;
  if (clipped_term < unclipped_term) return {clipped_term, T(0), true};
  return {unclipped_term, advantage, false};
}

}  // namespace rlrepro::algos
