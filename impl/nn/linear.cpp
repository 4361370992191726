#include "nn/linear.hpp"

#include <cmath>

#include "core/error.hpp"
#include "nn/activation.hpp"
#include "nn/assign_product.hpp"

namespace rlrepro::nn {

template <typename T>
Linear<T>::Linear(int in_features, int out_features) : in_(in_features), out_(out_features) {
  if (in_features <= 0 || out_features <= 0)
    fail("Linear: in_features and out_features must be positive, got ", in_features, " and ", out_features);
}

template <typename T>
Linear<T>::Linear(const Linear& o)
    : weight(o.weight), weight_grad(o.weight_grad), bias(o.bias), bias_grad(o.bias_grad), in_(o.in_), out_(o.out_) {}

template <typename T>
Linear<T>& Linear<T>::operator=(const Linear& o) {
  if (this == &o) return *this;
  in_ = o.in_;
  out_ = o.out_;
  bind(const_cast<T*>(o.weight.data()), const_cast<T*>(o.weight_grad.data()));
  return *this;
}

template <typename T>
void Linear<T>::bind(T* params, T* grads) {
  // Placement new is how Eigen documents re-pointing a Map.
  new (&weight) MatMap<T>(params, out_, in_);
  new (&bias) VecMap<T>(params + Eigen::Index(out_) * in_, out_);
  new (&weight_grad) MatMap<T>(grads, out_, in_);
  new (&bias_grad) VecMap<T>(grads + Eigen::Index(out_) * in_, out_);
}

namespace {

// Whether y = W x + b may be formed as y = b, then y += W x inside Eigen's product, giving exactly the
// bits of y = W x (after Eigen's zero fill), then y += b -- and so saving the zero fill. Each of
// Eigen 3.4's GEMM and matrix-vector kernels ends an accumulation with C = fma(acc, alpha = 1, C) (or
// C += 1 * acc), i.e. round(acc + C); from C = b that is round(acc + b) = round(round(acc + 0) + b),
// provided
//  - the product accumulates into C once: the GEMM's depth block kc (Eigen's own blocking rule)
//    covers all in_features, and a matrix-vector product (one sample) has fewer than 128 inputs,
//    from where Eigen's column-major kernel updates C block by block;
//  - it is not one of the tiny products Eigen evaluates coefficient by coefficient; and
//  - no bias is -0: with acc = -0 the zero fill gives +0 + -0 = +0, but -0 + -0 = -0.
// A layer's output with one row (a critic's Q) goes through the row-major matrix-vector kernel,
// one complete dot product per sample, so it qualifies whatever the batch. Any other Eigen version
// takes the zero fill.
template <typename T>
bool bias_first_is_exact(Eigen::Index in, Eigen::Index out, Eigen::Index batch, const T* bias) {
  if constexpr (!(EIGEN_WORLD_VERSION == 3 && EIGEN_MAJOR_VERSION == 4 && EIGEN_MINOR_VERSION == 0)) return false;
  if (in + out + batch < EIGEN_GEMM_TO_COEFFBASED_THRESHOLD) return false;
  if (batch == 1) {
    if (in >= 128) return false;
  } else if (out > 1) {
    Eigen::Index kc = in, mc = out, nc = batch;
    Eigen::internal::computeProductBlockingSizes<T, T, 1>(kc, mc, nc, Eigen::Index(1));
    if (kc < in) return false;
  }
  for (Eigen::Index r = 0; r < out; ++r)
    if (bias[r] == T(0) && std::signbit(bias[r])) return false;
  return true;
}

// y = W x + b, bias first where that is exact (above), else after the product. The bias (and ReLU)
// passes run over raw column pointers: Eigen's loop over a strided block spends more on per-column
// alignment bookkeeping than on the additions of a 64-row column. One IEEE addition per element
// either way, so the bits are those of y = W x; y.colwise() += bias. Compiled without GCC's
// loop-to-memcpy rewrite, which would make the bias copy one library call per column.
template <typename T>
__attribute__((optimize("no-tree-loop-distribute-patterns")))
void affine(const MatMap<T>& weight, const VecMap<T>& bias, const ConstMatRef<T>& x, MatRef<T>& y, bool relu_after) {
  const T* b = bias.data();
  const Eigen::Index rows = y.rows();
  if (bias_first_is_exact<T>(weight.cols(), rows, x.cols(), b)) {
    for (Eigen::Index c = 0; c < y.cols(); ++c) {
      T* col = y.col(c).data();
      for (Eigen::Index r = 0; r < rows; ++r) col[r] = b[r];
    }
    y.noalias() += weight * x;
    if (relu_after)
      for (Eigen::Index c = 0; c < y.cols(); ++c) {
        T* col = y.col(c).data();
        for (Eigen::Index r = 0; r < rows; ++r) col[r] = relu(col[r]);
      }
    return;
  }
  assign_product<T>(y, weight, x);
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    T* col = y.col(c).data();
    if (relu_after)
      for (Eigen::Index r = 0; r < rows; ++r) col[r] = relu(col[r] + b[r]);
    else
      for (Eigen::Index r = 0; r < rows; ++r) col[r] += b[r];
  }
}

}  // namespace

template <typename T>
void Linear<T>::forward(const ConstMatRef<T>& x, MatRef<T> y) const {
  affine<T>(weight, bias, x, y, false);
}

template <typename T>
void Linear<T>::forward_relu(const ConstMatRef<T>& x, MatRef<T> y) const {
  affine<T>(weight, bias, x, y, true);
}

template <typename T>
void Linear<T>::backward(const ConstMatRef<T>& x, const ConstMatRef<T>& dy, MatRef<T>* dx) {
  weight_grad.noalias() += dy * x.transpose();
  bias_grad += dy.rowwise().sum();
  if (dx) assign_product<T>(*dx, weight.transpose(), dy);
}

template class Linear<float>;
template class Linear<double>;

}  // namespace rlrepro::nn
