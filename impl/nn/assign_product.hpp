#pragma once
// dst = lhs * rhs for a GEMM into a workspace block, with Eigen's own kernels. Eigen zero-fills dst
// before its GEMM accumulates into it; through a strided Ref that fill is one memset call per column
// plus alignment bookkeeping, which for the 64-unit layers of a small network costs as much as the
// GEMM's packing. Workspace blocks are usually contiguous (a matrix with exactly the block's row
// count), and then dst is viewed as a plain Map, so the fill is one memset. The GEMM receives the
// same pointers and strides either way, so the result has the same bits. Products small enough for
// Eigen's coefficient-based path (which chooses its traversal from the destination's type) keep
// the Ref.
#include <Eigen/Core>

#include "nn/types.hpp"

namespace rlrepro::nn {

template <typename T, typename Lhs, typename Rhs>
void assign_product(MatRef<T> dst, const Lhs& lhs, const Rhs& rhs) {
  const bool coefficient_based = rhs.rows() + dst.rows() + dst.cols() < EIGEN_GEMM_TO_COEFFBASED_THRESHOLD;
  if (dst.outerStride() == dst.rows() && !coefficient_based) {
    MatMap<T> contiguous(dst.data(), dst.rows(), dst.cols());
    contiguous.noalias() = lhs * rhs;
  } else {
    dst.noalias() = lhs * rhs;
  }
}

}  // namespace rlrepro::nn
