#pragma once
// Divergence checks shared by the off-policy learners: a loss, a parameter vector or an output that
// is not finite stops the run with a DivergenceError naming the quantity ("critic 1 parameters",
// "actor loss"), which the training loop records with the step in final.json.
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "algos/agent.hpp"

namespace rlrepro::algos {

// Plain loops: Eigen's vectorised allFinite() trips GCC 12's spurious -Wmaybe-uninitialized under
// AVX-512. Contiguous data (parameter vectors, checked after every update) gets a loop without an
// early exit, which GCC vectorises: with 4 networks of a few thousand parameters each, the
// element-by-element test with its branch cost as much as an optimiser step.
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  using T = typename Derived::Scalar;
  if constexpr (bool(Derived::Flags & Eigen::DirectAccessBit) && Derived::IsVectorAtCompileTime &&
                Derived::InnerStrideAtCompileTime == 1 && std::is_floating_point_v<T>) {
    const T* p = m.derived().data();
    int not_finite = 0;
    for (Eigen::Index i = 0; i < m.size(); ++i) not_finite |= !(std::abs(p[i]) <= std::numeric_limits<T>::max());
    return not_finite == 0;
  } else {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        if (!std::isfinite(m(r, c))) return false;
    return true;
  }
}

inline void require_finite(double value, const char* quantity) {
  if (!std::isfinite(value)) throw DivergenceError(quantity);
}

template <typename Derived>
void require_all_finite(const Eigen::DenseBase<Derived>& m, const char* quantity) {
  if (!all_finite(m)) throw DivergenceError(quantity);
}

}  // namespace rlrepro::algos
