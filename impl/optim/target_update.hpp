#pragma once
// Target-network updates on flat parameter vectors.
//   soft (Polyak): target <- tau * source + (1 - tau) * target, evaluated as
//                  target * (1 - tau) + tau * source, the order of Stable-Baselines3's
//                  polyak_update (mul_(1 - tau) then add_(source, alpha=tau));
//   hard:          target <- source (DQN's periodic copy; tau = 1).
// Arguments may be Vectors, Maps or segments; sizes must match. No heap allocation.
#include <Eigen/Core>

#include "core/error.hpp"

namespace rlrepro::optim {

template <typename DstDerived, typename SrcDerived>
void soft_update(const Eigen::MatrixBase<DstDerived>& target, const Eigen::MatrixBase<SrcDerived>& source, double tau) {
  if (!(tau >= 0.0 && tau <= 1.0)) fail("soft_update: tau must be in [0, 1], got ", tau);
  if (target.size() != source.size())
    fail("soft_update: target has ", target.size(), " parameters, source has ", source.size());
  using T = typename DstDerived::Scalar;
  auto& dst = const_cast<Eigen::MatrixBase<DstDerived>&>(target);  // Eigen's idiom for writable temporaries
  dst = dst * static_cast<T>(1.0 - tau) + static_cast<T>(tau) * source;
}

template <typename DstDerived, typename SrcDerived>
void hard_update(const Eigen::MatrixBase<DstDerived>& target, const Eigen::MatrixBase<SrcDerived>& source) {
  if (target.size() != source.size())
    fail("hard_update: target has ", target.size(), " parameters, source has ", source.size());
  const_cast<Eigen::MatrixBase<DstDerived>&>(target) = source;
}

}  // namespace rlrepro::optim
