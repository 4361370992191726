// Linear's and the activations' hand-written passes (bias in place of Eigen's zero fill, bias and
// ReLU fused, raw-pointer loops) must give exactly the bits of the plain Eigen expressions they
// replaced: the learning tests and the replications compare curves bit for bit. The reference of
// every check here is that plain expression, evaluated into a destination of the same kind (a
// tiny product's bits depend on whether Eigen sees a contiguous or a strided destination):
//   y = W * x;  y.colwise() += b;  y = y.cwiseMax(0)        (forward, forward_relu)
//   dx = (y.array() > 0).select(dy, 0)                       (ReLU backward)
// over shapes that reach each of Eigen's product paths: GEMM, the row-major matrix-vector kernel
// (one output), the column-major one (one sample; from 128 inputs on it works in column blocks), the
// coefficient-based evaluation of tiny products, a GEMM deeper than Eigen's depth block, and a
// destination that is a strided block.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/rng.hpp"
#include "nn/activation.hpp"
#include "nn/linear.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::nn {
namespace {

template <typename T>
bool same_bits(const Eigen::Ref<const Mat<T>>& a, const Eigen::Ref<const Mat<T>>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index c = 0; c < a.cols(); ++c)
    if (std::memcmp(a.col(c).data(), b.col(c).data(), sizeof(T) * a.rows()) != 0) return false;
  return true;
}

template <typename T>
Mat<T> random_matrix(Rng& rng, Eigen::Index rows, Eigen::Index cols) {
  Mat<T> m(rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index r = 0; r < rows; ++r) m(r, c) = T(rng.uniform(-1, 1));
  return m;
}

struct Shape {
  int in, out, batch;
};

// GEMM (small and deep), row-major gemv (out 1), column-major gemv (batch 1, below and above 128
// inputs), coefficient-based (3 + 4 + 2 < 20).
const Shape kShapes[] = {{3, 64, 100}, {64, 64, 100}, {64, 2, 100}, {64, 1, 100}, {4, 64, 1},  {64, 64, 1},
                         {200, 8, 1},  {3, 4, 2},     {1, 5, 3},    {1500, 24, 30}, {256, 256, 7}};

template <typename T>
void check_forward(const Shape& s, bool strided_output) {
  Rng rng(11, uint64_t(s.in) * 1000 + s.out);
  Linear<T> layer(s.in, s.out);
  Vec<T> params(layer.param_count()), grads(layer.param_count());
  for (Eigen::Index i = 0; i < params.size(); ++i) params(i) = T(rng.uniform(-1, 1));
  layer.bind(params.data(), grads.data());
  // Exact zeros and negative zeros: rows of W that are 0, inputs that are 0, a bias of -0. These
  // are where a sign of zero could depend on the order of the bias and the product.
  layer.weight.row(0).setZero();
  layer.bias(0) = -T(0);
  if (s.out > 1) layer.bias(1) = T(0);
  Mat<T> x = random_matrix<T>(rng, s.in, s.batch);
  x.col(0).setZero();
  for (bool relu : {false, true}) {
    // The output either fills its matrix (contiguous) or is a block of a taller one (strided).
    Mat<T> buffer = Mat<T>::Constant(s.out + (strided_output ? 5 : 0), s.batch, T(7));
    Mat<T> expected_buffer = buffer;
    MatRef<T> expected = expected_buffer.topRows(s.out);
    expected.noalias() = layer.weight * x;
    expected.colwise() += layer.bias;
    if (relu) expected = expected.cwiseMax(T(0));
    auto y = buffer.topRows(s.out);
    if (relu)
      layer.forward_relu(x, y);
    else
      layer.forward(x, y);
    EXPECT_TRUE(same_bits<T>(y, expected)) << s.in << "x" << s.out << " batch " << s.batch << " relu " << relu
                                           << " strided " << strided_output;
  }
  // A bias of -0 with an exactly zero product (row 0, column 0) must come out as Eigen gives it.
  Mat<T> y(s.out, s.batch);
  layer.forward(x, y);
  Mat<T> expected = layer.weight * x;
  expected.colwise() += layer.bias;
  EXPECT_EQ(std::signbit(y(0, 0)), std::signbit(expected(0, 0)));
}

TEST(NnLinearBits, ForwardMatchesPlainEigenBitForBitFloat) {
  for (const Shape& s : kShapes)
    for (bool strided : {false, true}) check_forward<float>(s, strided);
}

TEST(NnLinearBits, ForwardMatchesPlainEigenBitForBitDouble) {
  for (const Shape& s : kShapes)
    for (bool strided : {false, true}) check_forward<double>(s, strided);
}

TEST(NnLinearBits, ForwardWithNonzeroBiasesOnlyMatchesToo) {
  // The common case (no -0 bias), where the bias goes in before the product.
  for (const Shape& s : kShapes) {
    Rng rng(5, uint64_t(s.batch));
    Linear<float> layer(s.in, s.out);
    Vec<float> params(layer.param_count()), grads(layer.param_count());
    for (Eigen::Index i = 0; i < params.size(); ++i) params(i) = float(rng.uniform(0.1, 1)) * (i % 2 ? 1.f : -1.f);
    layer.bind(params.data(), grads.data());
    const Mat<float> x = random_matrix<float>(rng, s.in, s.batch);
    Mat<float> expected = layer.weight * x;
    expected.colwise() += layer.bias;
    expected = expected.cwiseMax(0.f);
    Mat<float> y(s.out, s.batch);
    layer.forward_relu(x, y);
    EXPECT_TRUE(same_bits<float>(y, expected)) << s.in << "x" << s.out << " batch " << s.batch;
  }
}

TEST(NnLinearBits, ReluPassesNanAndNegativeZeroLikeStdMax) {
  // std::max(v, 0) -- and so Eigen's cwiseMax(0), scalar or vectorised -- keeps NaN and -0.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Mat<float> y(19, 3);  // 19 rows: vector body and scalar tail per column
  Rng rng(3);
  y = random_matrix<float>(rng, 19, 3);
  y(0, 0) = nan;
  y(18, 1) = nan;
  y(5, 2) = -0.f;
  y(17, 2) = -0.f;
  Mat<float> expected = y.cwiseMax(0.f);
  activation_forward<float>(Activation::ReLU, y);
  EXPECT_TRUE(same_bits<float>(y, expected));
  EXPECT_TRUE(std::isnan(y(0, 0)) && std::isnan(y(18, 1)));
  EXPECT_TRUE(std::signbit(y(5, 2)));
}

TEST(NnLinearBits, ReluBackwardMatchesSelect) {
  Rng rng(4);
  Mat<float> y = random_matrix<float>(rng, 37, 9), dy = random_matrix<float>(rng, 37, 9);
  y(0, 0) = 0.f;
  y(1, 0) = -0.f;
  y(2, 0) = std::numeric_limits<float>::quiet_NaN();
  const Mat<float> expected = (y.array() > 0.f).select(dy, 0.f);
  Mat<float> dx(37, 9);
  activation_backward<float>(Activation::ReLU, y, dy, dx);
  EXPECT_TRUE(same_bits<float>(dx, expected));
  activation_backward<float>(Activation::ReLU, y, dy, dy);  // in place, as Sequential uses it
  EXPECT_TRUE(same_bits<float>(dy, expected));
}

TEST(NnLinearBits, SequentialForwardMatchesLayerByLayerEigen) {
  // The fused Linear+ReLU and the skipped copy of the input, against each layer evaluated alone;
  // tanh layers and an activation after an activation are not fused.
  Rng rng(8);
  for (int variant = 0; variant < 3; ++variant) {
    Sequential<float> net(5);
    net.linear(64).activation(Activation::ReLU).linear(33);
    if (variant == 1) net.activation(Activation::Tanh).activation(Activation::ReLU);
    if (variant == 2) net.activation(Activation::ReLU).activation(Activation::ReLU);
    net.linear(3);
    for (Eigen::Index i = 0; i < net.param_count(); ++i) net.params()(i) = float(rng.uniform(-0.5, 0.5));
    const Mat<float> x = random_matrix<float>(rng, 5, 40);
    auto ws = net.make_workspace(40);
    const Mat<float> got = net.forward(x, ws);
    Mat<float> h = x;
    for (size_t i = 0; i < net.layer_count(); ++i) {
      if (const auto* l = std::get_if<Linear<float>>(&net.layer(i))) {
        Mat<float> next = l->weight * h;
        next.colwise() += l->bias;
        h = next;
      } else if (std::get<Activation>(net.layer(i)) == Activation::ReLU) {
        h = h.cwiseMax(0.f);
      } else {
        activation_forward<float>(Activation::Tanh, h);  // unchanged code: the same call as the network's
      }
    }
    EXPECT_TRUE(same_bits<float>(got, h)) << "variant " << variant;
  }
}

}  // namespace
}  // namespace rlrepro::nn
