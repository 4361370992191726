#pragma once
// The one place where the network layers' products choose their kernel: float goes to our GEMM
// (nn/gemm.hpp: register-tiled, bias and ReLU fused), double (the finite-difference gradient
// tests) to Eigen's product, and float too while a benchmark has set FloatProducts::eigen
// (nn/float_products.hpp). Shapes: op(a) is c.rows() x k, op(b) is k x c.cols().
#include <Eigen/Core>

#include "core/error.hpp"
#include "nn/activation.hpp"
#include "nn/assign_product.hpp"
#include "nn/float_products.hpp"
#include "nn/gemm.hpp"
#include "nn/types.hpp"

namespace rlrepro::nn {

// The depth k of c = op(a) op(b); throws Error (naming `who`) when the shapes do not fit.
template <typename T>
Eigen::Index product_depth(const char* who, Trans ta, const ConstMatRef<T>& a, Trans tb, const ConstMatRef<T>& b,
                           const MatRef<T>& c) {
  const Eigen::Index k = ta == Trans::no ? a.cols() : a.rows();
  if ((ta == Trans::no ? a.rows() : a.cols()) != c.rows() || (tb == Trans::no ? b.rows() : b.cols()) != k ||
      (tb == Trans::no ? b.cols() : b.rows()) != c.cols())
    fail(who, ": shapes do not fit (a ", a.rows(), "x", a.cols(), ", b ", b.rows(), "x", b.cols(), ", c ", c.rows(), "x",
         c.cols(), ")");
  return k;
}

// c = op(a) op(b), or c += op(a) op(b) when accumulate.
template <typename T>
void matmul(Trans ta, const ConstMatRef<T>& a, Trans tb, const ConstMatRef<T>& b, MatRef<T> c, bool accumulate) {
  const Eigen::Index k = product_depth<T>("matmul", ta, a, tb, b, c);
  if constexpr (std::is_same_v<T, float>) {
    if (float_products() == FloatProducts::gemm) {
      gemm(ta, tb, int(c.rows()), int(c.cols()), int(k), a.data(), int(a.outerStride()), b.data(),
           int(b.outerStride()), c.data(), int(c.outerStride()), accumulate);
      return;
    }
  }
  if (ta == Trans::no && tb == Trans::no) {
    if (accumulate) c.noalias() += a * b;
    else assign_product<T>(c, a, b);
  } else if (ta == Trans::no) {
    if (accumulate) c.noalias() += a * b.transpose();
    else assign_product<T>(c, a, b.transpose());
  } else if (tb == Trans::no) {
    if (accumulate) c.noalias() += a.transpose() * b;
    else assign_product<T>(c, a.transpose(), b);
  } else {
    if (accumulate) c.noalias() += a.transpose() * b.transpose();
    else assign_product<T>(c, a.transpose(), b.transpose());
  }
}

// c = op(a) op(b) where relu_y > 0, else 0: the gradient below a ReLU whose output is relu_y,
// i.e. matmul followed by activation_backward(ReLU, relu_y, c, c), with the select fused into the
// product's epilogue for float (one pass less over c; the same bits).
template <typename T>
void matmul_relu_backward(Trans ta, const ConstMatRef<T>& a, Trans tb, const ConstMatRef<T>& b,
                          const ConstMatRef<T>& relu_y, MatRef<T> c) {
  if (relu_y.rows() != c.rows() || relu_y.cols() != c.cols())
    fail("matmul_relu_backward: the ReLU's output is ", relu_y.rows(), "x", relu_y.cols(), ", the product ", c.rows(),
         "x", c.cols());
  if constexpr (std::is_same_v<T, float>) {
    if (float_products() == FloatProducts::gemm) {
      const Eigen::Index k = product_depth<T>("matmul_relu_backward", ta, a, tb, b, c);
      const GemmEpilogue ep{nullptr, false, relu_y.data(), int(relu_y.outerStride())};
      gemm(ta, tb, int(c.rows()), int(c.cols()), int(k), a.data(), int(a.outerStride()), b.data(),
           int(b.outerStride()), c.data(), int(c.outerStride()), false, &ep);
      return;
    }
  }
  matmul<T>(ta, a, tb, b, c, false);
  activation_backward<T>(Activation::ReLU, relu_y, c, c);
}

// y = relu?(w x + bias), bias one value per row of y.
template <typename T>
void affine(const ConstMatRef<T>& w, const T* bias, const ConstMatRef<T>& x, MatRef<T> y, bool relu_after) {
  if constexpr (std::is_same_v<T, float>) {
    if (float_products() == FloatProducts::gemm) {
      if (w.rows() != y.rows() || w.cols() != x.rows() || x.cols() != y.cols())
        fail("affine: shapes do not fit (w ", w.rows(), "x", w.cols(), ", x ", x.rows(), "x", x.cols(), ", y ",
             y.rows(), "x", y.cols(), ")");
      const GemmEpilogue ep{bias, relu_after};
      gemm(Trans::no, Trans::no, int(y.rows()), int(y.cols()), int(w.cols()), w.data(), int(w.outerStride()),
           x.data(), int(x.outerStride()), y.data(), int(y.outerStride()), false, &ep);
      return;
    }
  }
  matmul<T>(Trans::no, w, Trans::no, x, y, false);
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    T* col = y.col(c).data();
    for (Eigen::Index r = 0; r < y.rows(); ++r) {
      const T v = bias ? col[r] + bias[r] : col[r];
      col[r] = relu_after ? nn::relu(v) : v;
    }
  }
}

}  // namespace rlrepro::nn
