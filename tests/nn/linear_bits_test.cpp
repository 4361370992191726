// Linear's products and the activations' hand-written passes, against independent computations:
//  - float layers run on the GEMM (nn/gemm.hpp), whose documented order is a sequential fma chain
//    over the inputs, then + bias, then ReLU; the reference here is that loop written with
//    std::fma (for one output row, whose dot-product order is its own, the double-precision
//    product within the forward error bound);
//  - double layers run on Eigen; the reference is the plain Eigen expression
//      y = W * x;  y.colwise() += b;  y = y.cwiseMax(0)
//  - ReLU forward and backward against std::max / select (NaN and -0 pass through);
//  - the float backward (dW, db, dx) against the double backward of the same values, which the
//    finite-difference tests (gradient_test.cpp) check, within the same error bound.
// Over shapes that reach every path: small and deep products (k above one cache block), one
// output, one sample, tiny products, and strided destinations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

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

// The float layer's documented result: per element a sequential fma chain over the inputs, then
// + bias, then ReLU (gemm.cpp). For a single output row, the double-precision product within the
// forward error bound 2 (k + 2) eps (sum |w x| + |b|) instead.
void expect_documented_float(const Linear<float>& layer, const Mat<float>& x, const Eigen::Ref<const Mat<float>>& y,
                             bool relu, const std::string& what) {
  const double eps = std::numeric_limits<float>::epsilon();
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (Eigen::Index r = 0; r < layer.weight.rows(); ++r) {
      if (layer.weight.rows() == 1) {
        double sum = layer.bias(r), mag = std::fabs(layer.bias(r));
        for (Eigen::Index l = 0; l < x.rows(); ++l) {
          sum += double(layer.weight(r, l)) * x(l, c);
          mag += std::fabs(double(layer.weight(r, l)) * x(l, c));
        }
        if (relu) sum = sum < 0 ? 0 : sum;
        ASSERT_LE(std::fabs(y(r, c) - sum), 2.0 * (x.rows() + 2) * eps * mag + 1e-30) << what;
        continue;
      }
      float v = 0.f;
      for (Eigen::Index l = 0; l < x.rows(); ++l) v = std::fma(layer.weight(r, l), x(l, c), v);
      v += layer.bias(r);
      if (relu) v = v < 0.f ? 0.f : v;
      const float got = y(r, c);
      ASSERT_EQ(std::memcmp(&v, &got, sizeof v), 0) << what << " at (" << r << ", " << c << "): " << got << " vs " << v;
    }
}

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
    auto y = buffer.topRows(s.out);
    if (relu)
      layer.forward_relu(x, y);
    else
      layer.forward(x, y);
    const std::string what = cat(s.in, "x", s.out, " batch ", s.batch, " relu ", relu, " strided ", strided_output);
    if (strided_output) {
      EXPECT_TRUE((buffer.bottomRows(5).array() == T(7)).all()) << what << ": wrote below the block";
    }
    if constexpr (std::is_same_v<T, float>) {
      expect_documented_float(layer, x, y, relu, what);
    } else {
      Mat<T> expected_buffer = Mat<T>::Constant(buffer.rows(), buffer.cols(), T(7));
      MatRef<T> expected = expected_buffer.topRows(s.out);
      expected.noalias() = layer.weight * x;
      expected.colwise() += layer.bias;
      if (relu) expected = expected.cwiseMax(T(0));
      EXPECT_TRUE(same_bits<T>(y, expected)) << what;
    }
  }
}

TEST(NnLinearBits, FloatForwardIsTheDocumentedFmaOrder) {
  for (const Shape& s : kShapes)
    for (bool strided : {false, true}) check_forward<float>(s, strided);
}

TEST(NnLinearBits, DoubleForwardMatchesPlainEigenBitForBit) {
  for (const Shape& s : kShapes)
    for (bool strided : {false, true}) check_forward<double>(s, strided);
}

TEST(NnLinearBits, FloatBackwardMatchesTheDoubleBackwardWithinTheErrorBound) {
  const double eps = std::numeric_limits<float>::epsilon();
  for (const Shape& s : kShapes) {
    Rng rng(21, uint64_t(s.in) * 7 + s.batch);
    Linear<float> lf(s.in, s.out);
    Linear<double> ld(s.in, s.out);
    Vec<float> pf(lf.param_count()), gf = Vec<float>::Constant(lf.param_count(), 0.25f);
    Vec<double> pd(ld.param_count()), gd(ld.param_count());
    for (Eigen::Index i = 0; i < pf.size(); ++i) pd(i) = pf(i) = float(rng.uniform(-1, 1));
    gd = gf.cast<double>();  // backward accumulates into whatever the gradients hold
    lf.bind(pf.data(), gf.data());
    ld.bind(pd.data(), gd.data());
    const Mat<float> x = random_matrix<float>(rng, s.in, s.batch), dy = random_matrix<float>(rng, s.out, s.batch);
    Mat<float> dxf(s.in, s.batch);
    Mat<double> dxd(s.in, s.batch);
    MatRef<float> dxf_ref(dxf);
    MatRef<double> dxd_ref(dxd);
    lf.backward(x, dy, &dxf_ref);
    ld.backward(x.cast<double>(), dy.cast<double>(), &dxd_ref);
    // dW(r, c) = 0.25 + sum_b dy(r, b) x(c, b): bound with the magnitudes of those terms.
    const Mat<double> dw_mag = dy.cast<double>().cwiseAbs() * x.cast<double>().cwiseAbs().transpose();
    const Mat<double> dx_mag = lf.weight.cast<double>().cwiseAbs().transpose() * dy.cast<double>().cwiseAbs();
    for (Eigen::Index c = 0; c < s.in; ++c)
      for (Eigen::Index r = 0; r < s.out; ++r)
        ASSERT_LE(std::fabs(lf.weight_grad(r, c) - ld.weight_grad(r, c)),
                  2.0 * (s.batch + 2) * eps * (dw_mag(r, c) + 0.25) + 1e-30)
            << s.in << "x" << s.out << " dW(" << r << "," << c << ")";
    for (Eigen::Index b = 0; b < s.batch; ++b)
      for (Eigen::Index c = 0; c < s.in; ++c)
        ASSERT_LE(std::fabs(dxf(c, b) - dxd(c, b)), 2.0 * (s.out + 2) * eps * dx_mag(c, b) + 1e-30)
            << s.in << "x" << s.out << " dx(" << c << "," << b << ")";
    EXPECT_LE((lf.bias_grad.cast<double>() - ld.bias_grad).cwiseAbs().maxCoeff(),
              2.0 * (s.batch + 2) * eps * (dy.cast<double>().cwiseAbs().rowwise().sum().maxCoeff() + 0.25));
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

TEST(NnLinearBits, SequentialForwardMatchesLayerByLayerDocumentedOrder) {
  // The fused Linear+ReLU and the skipped copy of the input, against each layer evaluated alone by
  // the documented order; tanh layers and an activation after an activation are not fused.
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
        Mat<float> next(l->out_features(), h.cols());
        for (Eigen::Index c = 0; c < h.cols(); ++c)
          for (Eigen::Index r = 0; r < next.rows(); ++r) {
            float v = 0.f;
            for (Eigen::Index k = 0; k < h.rows(); ++k) v = std::fma(l->weight(r, k), h(k, c), v);
            next(r, c) = v + l->bias(r);
          }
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

TEST(NnLinearBits, SequentialBackwardMatchesLayerByLayerBackwardBitForBit) {
  // Sequential fuses a ReLU's backward into the product of the Linear above it (the select in the
  // GEMM's epilogue); here each layer's own backward() and activation_backward() run one after
  // the other on the layer-by-layer forward's values, and every gradient must have the same bits:
  // parameters' and the input's, for ReLU between layers, a ReLU as the first layer (its gradient
  // then goes straight to dx, or is not computed when no dx is asked for), tanh and ReLU after
  // ReLU (not fused below the first). The inputs are such that many units are inactive.
  Rng rng(9);
  for (int variant = 0; variant < 4; ++variant) {
    for (bool want_dx : {true, false}) {
      Sequential<float> net(7);
      if (variant == 2) net.activation(Activation::ReLU);
      net.linear(64).activation(Activation::ReLU).linear(40);
      if (variant == 1) net.activation(Activation::Tanh).activation(Activation::ReLU);
      if (variant == 3) net.activation(Activation::ReLU).activation(Activation::ReLU);
      else net.activation(Activation::ReLU);
      net.linear(3);
      for (Eigen::Index i = 0; i < net.param_count(); ++i) net.params()(i) = float(rng.uniform(-0.5, 0.5));
      const int batch = 37;
      const Mat<float> x = random_matrix<float>(rng, 7, batch);
      const Mat<float> dy = random_matrix<float>(rng, 3, batch);
      auto ws = net.make_workspace(batch);
      net.forward(x, ws);
      net.zero_grad();
      Mat<float> dx = Mat<float>::Constant(7, batch, 99.f);
      if (want_dx) net.backward(ws, dy, dx);
      else net.backward(ws, dy);

      Sequential<float> ref = net;  // its own parameters and gradients, the same values
      ref.zero_grad();
      std::vector<Mat<float>> input_of(ref.layer_count());
      Mat<float> h = x;
      for (size_t i = 0; i < ref.layer_count(); ++i) {
        input_of[i] = h;
        if (const auto* l = std::get_if<Linear<float>>(&ref.layer(i))) {
          Mat<float> next(l->out_features(), batch);
          l->forward(h, next);
          h = next;
        } else {
          activation_forward<float>(std::get<Activation>(ref.layer(i)), h);
        }
      }
      Mat<float> g = dy;
      for (size_t i = ref.layer_count(); i-- > 0;) {
        Mat<float> below(input_of[i].rows(), batch);
        if (auto* l = std::get_if<Linear<float>>(&ref.layer(i))) {
          MatRef<float> out(below);
          l->backward(input_of[i], g, &out);
        } else {
          const Mat<float> y = i + 1 < ref.layer_count() ? input_of[i + 1] : h;  // the activation's output
          activation_backward<float>(std::get<Activation>(ref.layer(i)), y, g, below);
        }
        g = below;
      }
      EXPECT_TRUE(std::memcmp(net.grads().data(), ref.grads().data(), sizeof(float) * net.param_count()) == 0)
          << "variant " << variant << " dx " << want_dx;
      if (want_dx) EXPECT_TRUE(same_bits<float>(dx, g)) << "variant " << variant;
      else EXPECT_TRUE((dx.array() == 99.f).all()) << "variant " << variant;
      long zeros = 0;
      for (Eigen::Index c = 0; c < batch; ++c)
        for (Eigen::Index r = 0; r < 64; ++r) zeros += input_of[variant == 2 ? 3 : 2](r, c) == 0.f;
      EXPECT_GT(zeros, 64 * batch / 5) << "variant " << variant << ": too few inactive units to test the mask";
    }
  }
}

}  // namespace
}  // namespace rlrepro::nn
