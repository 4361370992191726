#pragma once
// Divergence checks shared by the off-policy learners: a loss, a parameter vector or an output that
// is not finite stops the run with a DivergenceError naming the quantity ("critic 1 parameters",
// "actor loss"), which the training loop records with the step in final.json.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "algos/agent.hpp"

namespace rlrepro::algos {

// A plain loop: Eigen's vectorised allFinite() trips GCC 12's spurious -Wmaybe-uninitialized under
// AVX-512. Costs one pass over the data, small beside one GEMM of the update.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      if (!std::isfinite(m(r, c))) return false;
  return true;
}

inline void require_finite(double value, const char* quantity) {
  if (!std::isfinite(value)) throw DivergenceError(quantity);
}

template <typename Derived>
void require_all_finite(const Eigen::DenseBase<Derived>& m, const char* quantity) {
  if (!all_finite(m)) throw DivergenceError(quantity);
}

}  // namespace rlrepro::algos
