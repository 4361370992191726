// Conv2d's im2col + GEMM forward against a direct 7-loop convolution written from the definition
// (PyTorch's cross-correlation with zero padding).
#include <gtest/gtest.h>

#include "core/error.hpp"

#include "nn/gemm.hpp"
#include "nn/init.hpp"
#include "nn/sequential.hpp"
#include "tests/nn/gradcheck.hpp"

namespace rlrepro::nn {
namespace {

Eigen::MatrixXd direct_convolution(const Conv2d<double>& conv, const Eigen::MatrixXd& x) {
  const auto& s = conv.spec();
  Eigen::MatrixXd y(s.output_size(), x.cols());
  for (Eigen::Index b = 0; b < x.cols(); ++b)
    for (int o = 0; o < s.out_channels; ++o)
      for (int oy = 0; oy < s.out_height(); ++oy)
        for (int ox = 0; ox < s.out_width(); ++ox) {
          double acc = conv.bias(o);
          for (int c = 0; c < s.in_channels; ++c)
            for (int ky = 0; ky < s.kernel; ++ky)
              for (int kx = 0; kx < s.kernel; ++kx) {
                const int iy = oy * s.stride - s.padding + ky, ix = ox * s.stride - s.padding + kx;
                if (iy < 0 || iy >= s.in_height || ix < 0 || ix >= s.in_width) continue;
                acc += conv.weight(o, (c * s.kernel + ky) * s.kernel + kx) * x((c * s.in_height + iy) * s.in_width + ix, b);
              }
          y((o * s.out_height() + oy) * s.out_width() + ox, b) = acc;
        }
  return y;
}

TEST(NnConv2d, ForwardMatchesDirectConvolution) {
  const Conv2dSpec specs[] = {
      {.in_channels = 4, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3, .stride = 1, .padding = 0},
      {.in_channels = 3, .in_height = 7, .in_width = 9, .out_channels = 5, .kernel = 3, .stride = 2, .padding = 1},
      {.in_channels = 2, .in_height = 8, .in_width = 6, .out_channels = 3, .kernel = 4, .stride = 3, .padding = 2},
      {.in_channels = 1, .in_height = 3, .in_width = 3, .out_channels = 2, .kernel = 3, .stride = 1, .padding = 0},
  };
  Rng rng(7);
  for (const auto& s : specs) {
    Sequential<double> net(s.input_size());
    net.conv2d(s);
    init_pytorch_default(net, rng);
    const Eigen::MatrixXd x = testing::random_matrix(s.input_size(), 5, rng);
    auto ws = net.make_workspace(8);
    const Eigen::MatrixXd y = net.forward(x, ws);
    const Eigen::MatrixXd expected = direct_convolution(std::get<Conv2d<double>>(net.layer(0)), x);
    ASSERT_EQ(y.rows(), expected.rows());
    EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-12) << net.describe();
  }
}

// im2col written from its definition: one bounds test per value, no fast paths.
Eigen::MatrixXf naive_im2col(const Conv2dSpec& s, const Eigen::MatrixXf& x) {
  const int positions = s.out_height() * s.out_width();
  Eigen::MatrixXf cols(s.patch_size(), positions * x.cols());
  for (Eigen::Index b = 0; b < x.cols(); ++b)
    for (int oy = 0; oy < s.out_height(); ++oy)
      for (int ox = 0; ox < s.out_width(); ++ox)
        for (int c = 0; c < s.in_channels; ++c)
          for (int ky = 0; ky < s.kernel; ++ky)
            for (int kx = 0; kx < s.kernel; ++kx) {
              const int iy = oy * s.stride - s.padding + ky, ix = ox * s.stride - s.padding + kx;
              const bool inside = iy >= 0 && iy < s.in_height && ix >= 0 && ix < s.in_width;
              cols((c * s.kernel + ky) * s.kernel + kx, b * positions + oy * s.out_width() + ox) =
                  inside ? x((c * s.in_height + iy) * s.in_width + ix, b) : 0.f;
            }
  return cols;
}

const Conv2dSpec kIm2colSpecs[] = {
    {.in_channels = 4, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3, .stride = 1, .padding = 0},
    {.in_channels = 1, .in_height = 3, .in_width = 3, .out_channels = 2, .kernel = 3, .stride = 1, .padding = 0},
    {.in_channels = 3, .in_height = 7, .in_width = 9, .out_channels = 5, .kernel = 3, .stride = 2, .padding = 1},
    {.in_channels = 2, .in_height = 8, .in_width = 6, .out_channels = 3, .kernel = 4, .stride = 3, .padding = 2},
    {.in_channels = 2, .in_height = 9, .in_width = 11, .out_channels = 3, .kernel = 5, .stride = 1, .padding = 0},
    {.in_channels = 3, .in_height = 6, .in_width = 6, .out_channels = 2, .kernel = 1, .stride = 1, .padding = 0},
    {.in_channels = 2, .in_height = 9, .in_width = 9, .out_channels = 2, .kernel = 7, .stride = 1, .padding = 1},
};

TEST(NnConv2d, Im2colEqualsTheDefinitionValueForValue) {
  // Every fast path (K = 1..5 inner fields, K = 3's overlapping 4-value moves) against the
  // definition, on inputs whose values are all distinct so that a misplaced value shows.
  for (const auto& s : kIm2colSpecs) {
    const int batch = 3;
    Eigen::MatrixXf x(s.input_size(), batch);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = float(i + 1);
    Eigen::MatrixXf cols = Eigen::MatrixXf::Constant(s.patch_size(), s.out_height() * s.out_width() * batch, -1.f);
    im2col<float>(s, x, cols);
    const Eigen::MatrixXf expected = naive_im2col(s, x);
    EXPECT_EQ(cols, expected) << "in " << s.in_channels << "x" << s.in_height << "x" << s.in_width << ", k" << s.kernel
                              << " s" << s.stride << " p" << s.padding;
  }
}

TEST(NnConv2d, FloatForwardIsTheGemmOfIm2colPlusBiasBitForBit) {
  // The layer's float output against an independent composition: the definition's im2col, the
  // layers' GEMM (nn::gemm, no epilogue), then the bias added in float, placed in (channel,
  // position) order. The bias in the product's epilogue is the same one rounding, so the bits match.
  Rng rng(11);
  for (const auto& s : kIm2colSpecs) {
    Sequential<float> net(s.input_size());
    net.conv2d(s);
    init_pytorch_default(net, rng);
    const int batch = 4;
    Eigen::MatrixXf x(s.input_size(), batch);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = float(rng.normal());
    auto ws = net.make_workspace(batch);
    const Eigen::MatrixXf y = net.forward(x, ws);
    const auto& conv = std::get<Conv2d<float>>(net.layer(0));
    const Eigen::MatrixXf cols = naive_im2col(s, x);
    Eigen::MatrixXf prod(s.out_channels, cols.cols());
    gemm(Trans::no, Trans::no, s.out_channels, int(cols.cols()), s.patch_size(), conv.weight.data(), s.out_channels,
         cols.data(), s.patch_size(), prod.data(), s.out_channels, false);
    const int positions = s.out_height() * s.out_width();
    for (int b = 0; b < batch; ++b)
      for (int o = 0; o < s.out_channels; ++o)
        for (int p = 0; p < positions; ++p) {
          const float expected = prod(o, b * positions + p) + conv.bias(o);
          ASSERT_EQ(y(o * positions + p, b), expected) << "sample " << b << ", channel " << o << ", position " << p;
        }
  }
}

TEST(NnConv2d, OutputShapeFollowsPyTorchFormula) {
  // floor((H + 2p - k) / s) + 1, e.g. 10x10, k3, s1, p0 -> 8x8 (the MinAtar net's 16x8x8 = 1024 features).
  const Conv2dSpec s{.in_channels = 10, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3};
  EXPECT_EQ(s.out_height(), 8);
  EXPECT_EQ(s.output_size(), 1024);
  const Conv2dSpec t{.in_channels = 1, .in_height = 7, .in_width = 9, .out_channels = 1, .kernel = 3, .stride = 2, .padding = 1};
  EXPECT_EQ(t.out_height(), 4);
  EXPECT_EQ(t.out_width(), 5);
  Conv2dSpec bad = s;
  bad.stride = 0;
  EXPECT_THROW(bad.validate(), Error);
  EXPECT_THROW(Sequential<float>(99).conv2d(s), Error);  // 99 inputs, the spec needs 1000
}

}  // namespace
}  // namespace rlrepro::nn
