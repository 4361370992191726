// Conv2d's im2col + GEMM forward against a direct 7-loop convolution written from the definition
// (PyTorch's cross-correlation with zero padding).
#include <gtest/gtest.h>

#include "core/error.hpp"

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
