// Initialisers: support and moments of PyTorch's default uniform init, orthogonality of the
// orthogonal init, and determinism in the seed.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"

#include "nn/init.hpp"

namespace rlrepro::nn {
namespace {

TEST(NnInit, PyTorchDefaultUniformBoundsAndMoments) {
  Sequential<double> net = make_mlp<double>(100, {400}, 300);
  Rng rng(1);
  init_pytorch_default(net, rng);
  const auto& l0 = std::get<Linear<double>>(net.layer(0));
  const auto& l2 = std::get<Linear<double>>(net.layer(2));
  for (const auto* l : {&l0, &l2}) {
    const double bound = 1.0 / std::sqrt(double(l->in_features()));
    EXPECT_LE(l->weight.cwiseAbs().maxCoeff(), bound);
    EXPECT_LE(l->bias.cwiseAbs().maxCoeff(), bound);
    // U(-a, a): mean 0, variance a^2/3. With n >= 40000 draws the standard error of the mean is
    // a/sqrt(3n) <= 0.003a and of the variance about 0.0045 a^2/3, so 5 standard errors:
    const double n = double(l->weight.size());
    const double mean = l->weight.mean();
    const double var = (l->weight.array() - mean).square().mean();
    EXPECT_NEAR(mean, 0.0, 5 * bound / std::sqrt(3 * n));
    EXPECT_NEAR(var / (bound * bound / 3), 1.0, 5 * std::sqrt(0.8 / n));  // Var(u^2)/E(u^2)^2 = 4/5 for uniform
    // Values actually reach near the bound (not a narrower range): the max of n uniforms.
    EXPECT_GT(l->weight.cwiseAbs().maxCoeff(), 0.999 * bound);
  }
}

TEST(NnInit, ConvFanInIsChannelsTimesKernelArea) {
  Sequential<double> net(4 * 10 * 10);
  net.conv2d({.in_channels = 4, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3});
  Rng rng(2);
  init_pytorch_default(net, rng);
  const auto& c = std::get<Conv2d<double>>(net.layer(0));
  const double bound = 1.0 / std::sqrt(36.0);
  EXPECT_LE(c.weight.cwiseAbs().maxCoeff(), bound);
  EXPECT_GT(c.weight.cwiseAbs().maxCoeff(), 0.95 * bound);  // 576 draws: P(max < 0.95a) = 0.95^576 ~ 1e-13
}

TEST(NnInit, OrthogonalWithGain) {
  Rng rng(3);
  for (auto [rows, cols] : {std::pair{6, 10}, std::pair{10, 6}, std::pair{7, 7}}) {
    Eigen::MatrixXd w(rows, cols);
    const double gain = std::sqrt(2.0);
    orthogonal_fill<double>(w, gain, rng);
    // W W^T = gain^2 I for wide/square matrices, W^T W = gain^2 I for tall ones.
    const Eigen::MatrixXd gram = rows <= cols ? Eigen::MatrixXd(w * w.transpose()) : Eigen::MatrixXd(w.transpose() * w);
    EXPECT_LT((gram - gain * gain * Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff(), 1e-12)
        << rows << "x" << cols;
  }
  Sequential<float> net = make_mlp<float>(8, {16}, 4, Activation::Tanh);
  init_orthogonal(net, rng, {std::sqrt(2.0), 0.01});
  const auto& out = std::get<Linear<float>>(net.layer(2));  // 4 x 16: rows orthogonal
  const Eigen::MatrixXf gram = out.weight * out.weight.transpose();
  EXPECT_LT((gram - 1e-4f * Eigen::MatrixXf::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-9f);
  EXPECT_EQ(out.bias.cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_THROW(init_orthogonal(net, rng, {1.0, 1.0, 1.0}), Error);
}

TEST(NnInit, DeterministicInTheSeed) {
  auto make = [](uint64_t seed, bool orthogonal) {
    Sequential<float> net = make_mlp<float>(5, {7}, 3);
    Rng rng(seed);
    if (orthogonal) init_orthogonal(net, rng, {1.0});
    else init_pytorch_default(net, rng);
    return Eigen::VectorXf(net.params());
  };
  for (bool orth : {false, true}) {
    EXPECT_EQ(make(11, orth), make(11, orth));  // bit-identical
    EXPECT_NE(make(11, orth), make(12, orth));
  }
}

}  // namespace
}  // namespace rlrepro::nn
