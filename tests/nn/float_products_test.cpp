// The benchmarks' kernel switch (nn/float_products.hpp): with FloatProducts::eigen a float layer's
// forward is the plain Eigen expression  y = W * x;  y.colwise() += b;  y = y.cwiseMax(0),  bit for
// bit (as the double layers are, linear_bits_test.cpp), so `bench update --eigen` really times
// Eigen's product; the scope restores our GEMM, whose result is the documented fma order again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/rng.hpp"
#include "nn/float_products.hpp"
#include "nn/linear.hpp"

namespace rlrepro::nn {
namespace {

bool same_bits(const Mat<float>& a, const Mat<float>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * size_t(a.size())) == 0;
}

TEST(FloatProducts, TheEigenSwitchRunsPlainEigenAndTheScopeRestoresTheGemm) {
  Rng rng(3, 4);
  Linear<float> layer(64, 48);
  Vec<float> params(layer.param_count()), grads(layer.param_count());
  for (Eigen::Index i = 0; i < params.size(); ++i) params(i) = float(rng.uniform(-1, 1));
  layer.bind(params.data(), grads.data());
  Mat<float> x(64, 100);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = float(rng.uniform(-1, 1));

  Mat<float> eigen_expr(48, 100);
  eigen_expr.noalias() = layer.weight * x;
  eigen_expr.colwise() += layer.bias;
  eigen_expr = eigen_expr.cwiseMax(0.f);
  // Our GEMM's documented order: a sequential fma chain over the inputs, then + bias, then ReLU.
  Mat<float> fma_order(48, 100);
  for (Eigen::Index c = 0; c < 100; ++c)
    for (Eigen::Index r = 0; r < 48; ++r) {
      float v = 0.f;
      for (Eigen::Index l = 0; l < 64; ++l) v = std::fma(layer.weight(r, l), x(l, c), v);
      v += layer.bias(r);
      fma_order(r, c) = v < 0.f ? 0.f : v;
    }

  ASSERT_EQ(float_products(), FloatProducts::gemm);
  Mat<float> y(48, 100);
  {
    const ScopedFloatProducts eigen(FloatProducts::eigen);
    EXPECT_EQ(float_products(), FloatProducts::eigen);
    layer.forward_relu(x, y);
    EXPECT_TRUE(same_bits(y, eigen_expr)) << "the float forward on FloatProducts::eigen is not Eigen's expression";
  }
  EXPECT_EQ(float_products(), FloatProducts::gemm);
  layer.forward_relu(x, y);
  EXPECT_TRUE(same_bits(y, fma_order)) << "after the scope the float forward is not our GEMM's fma order";
}

}  // namespace
}  // namespace rlrepro::nn
