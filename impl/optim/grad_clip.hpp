#pragma once
// Global-norm gradient clipping with torch.nn.utils.clip_grad_norm_'s semantics (norm_type 2):
//   total = sqrt(sum over all vectors of sum g_i^2)
//   coef  = min(1, max_norm / (total + 1e-6));  every g *= coef
// and the pre-clip total is returned. Because of the 1e-6, torch also shrinks gradients whose norm
// lies within 1e-6 below max_norm (by a factor within 1e-6 of 1); so does this. Each vector's
// squared norm is computed in its own type (as torch computes per-tensor norms) and the squares are
// summed in double. A non-finite norm (NaN/inf gradient) leaves the gradients as they are and is
// returned, for the caller to report the step; torch (error_if_nonfinite=False) would multiply
// them by NaN instead.
//
// Each argument is any writable Eigen vector expression: a Vector, a Map into a flat gradient
// buffer, a segment. No heap allocation.
#include <cmath>

#include <Eigen/Core>

#include "core/error.hpp"

namespace rlrepro::optim {

template <typename... Derived>
double global_grad_norm(const Eigen::MatrixBase<Derived>&... grads) {
  const double sum_sq = (0.0 + ... + static_cast<double>(grads.squaredNorm()));
  return std::sqrt(sum_sq);
}

// Eigen's documented idiom for output arguments that may be temporaries (Map, block): take them by
// const reference and cast the constness away.
template <typename... Derived>
double clip_grad_norm(double max_norm, const Eigen::MatrixBase<Derived>&... grads) {
  if (!(max_norm > 0.0)) fail("clip_grad_norm: max_norm must be > 0, got ", max_norm);
  const double total = global_grad_norm(grads...);
  const double coef = max_norm / (total + 1e-6);
  if (coef < 1.0) {
    (..., (const_cast<Eigen::MatrixBase<Derived>&>(grads) *= static_cast<typename Derived::Scalar>(coef)));
  }
  return total;
}

}  // namespace rlrepro::optim
