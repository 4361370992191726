// Finite-difference checks (double) of every differentiable piece: layers, networks, input
// gradients, dueling aggregation and losses. The loss used to probe a network is <R, f(x)> with a
// fixed random R, so dL/df = R exactly.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"

#include "nn/dueling.hpp"
#include "nn/init.hpp"
#include "nn/loss.hpp"
#include "nn/sequential.hpp"
#include "tests/nn/gradcheck.hpp"

namespace rlrepro::nn {
namespace {

using testing::expect_gradients_close;
using testing::numeric_gradient;
using testing::random_matrix;

// Checks dL/dparams and dL/dx of net at a random input of batch B.
void check_network(Sequential<double> net, int batch, uint64_t seed, const char* what) {
  Rng rng(seed);
  init_pytorch_default(net, rng);
  // Move parameters off the default init's small range so tanh/relu are exercised on both sides.
  net.params() *= 2.0;
  Eigen::MatrixXd x = random_matrix(net.input_dim(), batch, rng);
  const Eigen::MatrixXd r = random_matrix(net.output_dim(), batch, rng);
  auto ws = net.make_workspace(batch + 3);  // larger than the batch: leftCols paths must hold
  auto loss = [&] { return (r.array() * net.forward(x, ws).array()).sum(); };

  net.zero_grad();
  loss();
  Eigen::MatrixXd dx(net.input_dim(), batch);
  net.backward(ws, r, dx);
  const Eigen::VectorXd analytic_params = net.grads();

  expect_gradients_close(analytic_params, numeric_gradient(net.params(), loss), what);
  const Eigen::VectorXd dx_flat = Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size());
  expect_gradients_close(dx_flat, numeric_gradient(x, loss), what);

  // Without dx requested, parameter gradients are the same (and accumulate: twice = 2x).
  net.zero_grad();
  loss();
  net.backward(ws, r);
  net.backward(ws, r);
  for (Eigen::Index i = 0; i < analytic_params.size(); ++i)
    ASSERT_NEAR(net.grads()(i), 2 * analytic_params(i), 1e-12 * std::max(1.0, std::abs(analytic_params(i)))) << what;
}

TEST(NnGradient, Linear) { check_network(Sequential<double>(5).linear(4), 7, 1, "linear"); }

TEST(NnGradient, Activations) {
  check_network(Sequential<double>(6).activation(Activation::ReLU), 5, 2, "relu");
  check_network(Sequential<double>(6).activation(Activation::Tanh), 5, 3, "tanh");
  check_network(Sequential<double>(6).activation(Activation::Identity), 5, 4, "identity");
  // Two activations in a row: the second must not overwrite what the first's backward needs.
  check_network(Sequential<double>(6).linear(5).activation(Activation::Tanh).activation(Activation::Tanh), 5, 5, "tanh∘tanh");
}

TEST(NnGradient, MlpReluIdentity) {
  check_network(make_mlp<double>(7, {9, 8}, 3, Activation::ReLU, Activation::Identity), 6, 6, "mlp relu");
}

TEST(NnGradient, MlpTanhTanh) {
  check_network(make_mlp<double>(4, {6, 5, 3}, 2, Activation::Tanh, Activation::Tanh), 4, 7, "mlp tanh");
}

TEST(NnGradient, MlpBatchOne) { check_network(make_mlp<double>(3, {5}, 2), 1, 8, "mlp batch 1"); }

TEST(NnGradient, Conv2dStrideAndPadding) {
  const Conv2dSpec specs[] = {
      {.in_channels = 2, .in_height = 5, .in_width = 5, .out_channels = 3, .kernel = 3, .stride = 1, .padding = 0},
      {.in_channels = 2, .in_height = 6, .in_width = 5, .out_channels = 2, .kernel = 3, .stride = 2, .padding = 1},
      {.in_channels = 1, .in_height = 4, .in_width = 7, .out_channels = 2, .kernel = 2, .stride = 3, .padding = 2},
  };
  uint64_t seed = 10;
  for (const auto& s : specs) check_network(Sequential<double>(s.input_size()).conv2d(s), 3, seed++, "conv2d");
}

TEST(NnGradient, ConvNetMinAtarShape) {
  // The MinAtar DQN shape, scaled down: conv 3x3 -> relu -> linear -> relu -> linear.
  const Conv2dSpec s{.in_channels = 3, .in_height = 5, .in_width = 5, .out_channels = 4, .kernel = 3};
  Sequential<double> net = make_conv_net<double>(s, {8}, 3);
  EXPECT_EQ(net.describe(), "75 -> conv 3x5x5 k3 s1 p0 -> 4x3x3 -> relu -> linear 8 -> relu -> linear 3");
  check_network(net, 4, 20, "convnet");
}

TEST(NnGradient, Dueling) {
  Rng rng(30);
  const int n_actions = 5, batch = 4;
  Eigen::MatrixXd value = random_matrix(1, batch, rng), adv = random_matrix(n_actions, batch, rng);
  const Eigen::MatrixXd r = random_matrix(n_actions, batch, rng);
  for (DuelingMode mode : {DuelingMode::Mean, DuelingMode::Max}) {
    Eigen::MatrixXd q(n_actions, batch), dv(1, batch), da(n_actions, batch);
    auto loss = [&] {
      dueling_forward<double>(value, adv, mode, q);
      return (r.array() * q.array()).sum();
    };
    dueling_backward<double>(adv, r, mode, dv, da);
    expect_gradients_close(Eigen::Map<Eigen::VectorXd>(dv.data(), dv.size()), numeric_gradient(value, loss), "dueling dV");
    expect_gradients_close(Eigen::Map<Eigen::VectorXd>(da.data(), da.size()), numeric_gradient(adv, loss), "dueling dA");
  }
}

TEST(NnDueling, ForwardMatchesDefinition) {
  // Q = V + A - mean_a A (eq. 3 of the D3QN paper) and V + A - max_a A, written out by hand.
  Eigen::MatrixXd value(1, 2), adv(3, 2), q(3, 2);
  value << 1.0, -2.0;
  adv << 1.0, 4.0, 2.0, -1.0, 6.0, 0.0;
  dueling_forward<double>(value, adv, DuelingMode::Mean, q);
  // column 0: mean(1,2,6) = 3; column 1: mean(4,-1,0) = 1
  EXPECT_DOUBLE_EQ(q(0, 0), 1.0 + 1.0 - 3.0);
  EXPECT_DOUBLE_EQ(q(2, 0), 1.0 + 6.0 - 3.0);
  EXPECT_DOUBLE_EQ(q(1, 1), -2.0 - 1.0 - 1.0);
  dueling_forward<double>(value, adv, DuelingMode::Max, q);
  EXPECT_DOUBLE_EQ(q(2, 0), 1.0);  // the greedy action's Q equals V
  EXPECT_DOUBLE_EQ(q(0, 1), -2.0);
  EXPECT_DOUBLE_EQ(q(1, 1), -2.0 - 1.0 - 4.0);
  Eigen::MatrixXd bad(2, 2);
  EXPECT_THROW(dueling_forward<double>(value, adv, DuelingMode::Mean, bad), Error);
}

// Loss gradient checks: predictions spread over [-3, 3] so both Huber branches are hit.
void check_loss(const char* what, const std::function<double(const Eigen::MatrixXd&, Eigen::MatrixXd&)>& loss_fn) {
  Rng rng(40);
  Eigen::MatrixXd pred = random_matrix(2, 6, rng, 1.5);
  Eigen::MatrixXd grad(2, 6), scratch(2, 6);
  loss_fn(pred, grad);
  auto value = [&] { return loss_fn(pred, scratch); };
  expect_gradients_close(Eigen::Map<Eigen::VectorXd>(grad.data(), grad.size()), numeric_gradient(pred, value), what);
}

TEST(NnGradient, Losses) {
  Rng rng(41);
  const Eigen::MatrixXd target = random_matrix(2, 6, rng, 1.5);
  Eigen::RowVectorXd w(6);
  w << 0.5, 1.0, 2.0, 0.1, 1.5, 0.7;
  check_loss("mse", [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return mse_loss<double>(p, target, g); });
  check_loss("mse weighted", [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return mse_loss<double>(p, target, w, g); });
  check_loss("huber", [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return huber_loss<double>(p, target, g); });
  check_loss("huber weighted d=0.5",
             [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return huber_loss<double>(p, target, w, g, 0.5); });
  check_loss("smooth_l1 b=2",
             [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return smooth_l1_loss<double>(p, target, g, 2.0); });
  check_loss("smooth_l1 weighted",
             [&](const Eigen::MatrixXd& p, Eigen::MatrixXd& g) { return smooth_l1_loss<double>(p, target, w, g); });
}

TEST(NnLoss, ValuesMatchHandComputation) {
  // One column of differences {0.5, -2, 3} against target 0; numbers worked out by hand.
  Eigen::MatrixXd p(3, 1), t = Eigen::MatrixXd::Zero(3, 1), g(3, 1);
  p << 0.5, -2.0, 3.0;
  EXPECT_NEAR(mse_loss<double>(p, t, g), (0.25 + 4 + 9) / 3, 1e-15);
  EXPECT_NEAR(g(1), 2 * -2.0 / 3, 1e-15);
  // Huber, delta 1: 0.125, 1.5, 2.5
  EXPECT_NEAR(huber_loss<double>(p, t, g), (0.125 + 1.5 + 2.5) / 3, 1e-15);
  EXPECT_NEAR(g(2), 1.0 / 3, 1e-15);
  // Huber delta 2 = 2 * smooth_l1 beta 2: 0.125, 2, 4 ; smooth_l1(b=2): 0.0625, 1, 2
  EXPECT_NEAR(huber_loss<double>(p, t, g, 2.0), (0.125 + 2 + 4) / 3, 1e-15);
  EXPECT_NEAR(smooth_l1_loss<double>(p, t, g, 2.0), (0.0625 + 1 + 2) / 3, 1e-15);
  // Per-sample weights scale each column's terms; mean over all elements.
  Eigen::MatrixXd p2(1, 2), t2 = Eigen::MatrixXd::Zero(1, 2), g2(1, 2);
  p2 << 1.0, 2.0;
  Eigen::RowVectorXd w(2);
  w << 3.0, 0.5;
  EXPECT_NEAR(mse_loss<double>(p2, t2, w, g2), (3.0 * 1 + 0.5 * 4) / 2, 1e-15);
  EXPECT_NEAR(g2(1), 0.5 * 2 * 2.0 / 2, 1e-15);
  EXPECT_THROW(mse_loss<double>(p2, t, g2), Error);
  EXPECT_THROW(huber_loss<double>(p, t, g, 0.0), Error);
}

}  // namespace
}  // namespace rlrepro::nn
