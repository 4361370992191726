// The DQN family's update in double precision: targets against hand-computed batches, where the
// loss gradient goes, the dueling head's identifiability, and finite differences of the full loss.
#include <cmath>

#include <gtest/gtest.h>

#include "algos/dqn/dqn_core.hpp"
#include "algos/dqn/dqn_settings.hpp"
#include "tests/dqn/support.hpp"

namespace rlrepro::algos {
namespace {

using testing::expect_gradients_close;
using testing::linear_layer;
using testing::numeric_gradient;
using testing::random_batch;
using testing::TinyBatch;

QNetworkSpec mlp_spec(int obs_dim, int n_actions, std::vector<int> hidden, bool dueling) {
  QNetworkSpec n;
  n.obs_shape = {obs_dim};
  n.n_actions = n_actions;
  n.hidden = std::move(hidden);
  n.dueling = dueling;
  return n;
}

// A 2 -> 2 (ReLU) -> 3 network whose hidden layer is the identity, so on positive inputs
// Q(s) = W2 s + b2 exactly and every Q-value below can be computed by hand.
struct HandNets {
  DqnSettings s;
  Rng rng{1};
  std::unique_ptr<DqnCore<double>> core;
  explicit HandNets(bool double_q) {
    s.double_q = double_q;
    s.gamma = 0.9;
    core = std::make_unique<DqnCore<double>>(s, mlp_spec(2, 3, {2}, false), 8, rng);
    for (QNetwork<double>* q : {&core->online(), &core->target()}) {
      linear_layer(*q, 0).weight.setIdentity();
      linear_layer(*q, 0).bias.setZero();
    }
    // Online W2 rows: (1, 0), (0, 1), (0.5, 0.5), bias 0.   Target W2 rows: (0, 1), (1, 0), (2, -1),
    // bias (0.1, 0.2, 0.3). The two nets rank the actions differently, so eq. 1 and eq. 4 disagree.
    linear_layer(core->online(), 2).weight << 1, 0, 0, 1, 0.5, 0.5;
    linear_layer(core->online(), 2).bias.setZero();
    linear_layer(core->target(), 2).weight << 0, 1, 1, 0, 2, -1;
    linear_layer(core->target(), 2).bias << 0.1, 0.2, 0.3;
  }
};

// Column 0: s' = (1, 2), not terminal.  online Q = (1, 2, 1.5) -> argmax 1; target Q = (2.1, 1.2, 0.3).
// Column 1: s' = (2, 1), terminated: y = r whatever the nets say.
// Column 2: s' = (3, 0.5), truncated by a time limit, stored as not terminated: bootstraps.
//           online Q = (3, 0.5, 1.75) -> argmax 0; target Q = (0.6, 3.2, 5.8).
TinyBatch hand_batch() {
  TinyBatch b;
  b.obs.resize(2, 3);
  b.obs << 1, 1, 1, 1, 1, 1;
  b.action.resize(1, 3);
  b.action << 0, 1, 2;
  b.next_obs.resize(2, 3);
  b.next_obs << 1, 2, 3, 2, 1, 0.5;
  b.reward.resize(3);
  b.reward << 0.5, -1, 2;
  b.terminated.resize(3);
  b.terminated << 0, 1, 0;
  return b;
}

TEST(DqnTargets, DoubleDqnTakesArgmaxFromOnlineAndValueFromTarget) {
  HandNets h(true);
  const TinyBatch b = hand_batch();
  h.core->compute_targets(b.view());
  // y = r + 0.9 * Q_target(s', argmax_a Q_online(s', a)): 0.5 + 0.9 * 1.2, -1, 2 + 0.9 * 0.6.
  EXPECT_NEAR(h.core->targets()(0, 0), 1.58, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 1), -1.0, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 2), 2.54, 1e-12);
}

TEST(DqnTargets, PlainDqnTakesTheTargetNetsMax) {
  HandNets h(false);
  const TinyBatch b = hand_batch();
  h.core->compute_targets(b.view());
  // y = r + 0.9 * max_a Q_target(s', a): 0.5 + 0.9 * 2.1, -1, 2 + 0.9 * 5.8.
  EXPECT_NEAR(h.core->targets()(0, 0), 2.39, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 1), -1.0, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 2), 7.22, 1e-12);
}

TEST(DqnTargets, TerminalCutsTheBootstrapAndNonTerminalKeepsIt) {
  HandNets h(false);
  TinyBatch b = hand_batch();
  b.terminated << 1, 0, 1;  // flip every flag: column 1 now bootstraps; target Q(2, 1) = (1.1, 2.2, 3.3)
  h.core->compute_targets(b.view());
  EXPECT_NEAR(h.core->targets()(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 1), -1.0 + 0.9 * 3.3, 1e-12);
  EXPECT_NEAR(h.core->targets()(0, 2), 2.0, 1e-12);
}

TEST(DqnLoss, SmoothL1GradientReachesOnlyTheTakenActionsQ) {
  HandNets h(false);
  TinyBatch b;
  // Two samples, both taking action 1, at s = (1, 2) and (2, 1). Terminal, so y = r.
  b.obs.resize(2, 2);
  b.obs << 1, 2, 2, 1;
  b.next_obs = b.obs;
  b.action.resize(1, 2);
  b.action << 1, 1;
  b.reward.resize(2);
  b.terminated = Eigen::RowVectorXd::Ones(2);
  // Online Q(s, 1) = s_2: 2 and 1. Errors Q - y: 2 - 1.6 = 0.4 (quadratic part), 1 - 4 = -3 (linear).
  b.reward << 1.6, 4.0;
  DqnUpdateStats st;
  const double loss = h.core->loss_and_gradient(b.view(), &st);
  // smooth L1 (beta 1), mean over 2: (0.5 * 0.4^2 + (3 - 0.5)) / 2.
  EXPECT_NEAR(loss, (0.08 + 2.5) / 2, 1e-12);
  EXPECT_NEAR(st.q_mean, 1.5, 1e-12);
  // dL/dQ = (0.4, -1) / 2; dL/dW2[1, :] = sum_b dL/dQ_b * h_b with h = s; other rows exactly zero.
  const auto& last = linear_layer(h.core->online(), 2);
  EXPECT_EQ(last.weight_grad.row(0).norm(), 0.0);
  EXPECT_EQ(last.weight_grad.row(2).norm(), 0.0);
  EXPECT_EQ(last.bias_grad(0), 0.0);
  EXPECT_EQ(last.bias_grad(2), 0.0);
  EXPECT_NEAR(last.weight_grad(1, 0), 0.2 * 1 - 0.5 * 2, 1e-12);
  EXPECT_NEAR(last.weight_grad(1, 1), 0.2 * 2 - 0.5 * 1, 1e-12);
  EXPECT_NEAR(last.bias_grad(1), 0.2 - 0.5, 1e-12);
}

TEST(DqnDueling, AggregationIsIdentifiableThroughTheNetwork) {
  Rng rng(7);
  QNetwork<double> q(mlp_spec(5, 4, {16}, true));
  q.init(rng);
  auto pass = q.make_pass(6);
  Eigen::MatrixXd x(5, 6);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = rng.normal();
  const Eigen::MatrixXd q1 = q.forward(x, pass);
  const Eigen::MatrixXd head = pass.head.leftCols(6);  // row 0: V, rows 1..4: A
  for (int j = 0; j < 6; ++j) {
    // Eq. 3: Q - V = A - mean_a A, whose mean over actions is zero: mean_a Q = V.
    EXPECT_NEAR(q1.col(j).mean(), head(0, j), 1e-12) << "column " << j;
    EXPECT_NEAR((q1.col(j).array() - head(0, j)).mean(), 0.0, 1e-12);
    for (int a = 1; a < 4; ++a) EXPECT_NEAR(q1(a, j) - q1(0, j), head(1 + a, j) - head(1, j), 1e-12);
  }
  // A constant added to every advantage (through the advantage biases) leaves Q unchanged: the
  // shift that made eq. 2 unidentifiable is removed by the mean subtraction.
  auto& last = std::get<nn::Linear<double>>(q.net().layer(q.net().layer_count() - 1));
  last.bias.tail(4).array() += 3.25;
  const Eigen::MatrixXd q2 = q.forward(x, pass);
  EXPECT_LT((q2 - q1).cwiseAbs().maxCoeff(), 1e-12);
  // Whereas the value bias moves every Q by exactly that amount.
  last.bias(0) += 0.5;
  const Eigen::MatrixXd q3 = q.forward(x, pass);
  EXPECT_LT(((q3 - q1).array() - 0.5).abs().maxCoeff(), 1e-12);
}

struct Variant {
  bool double_q, dueling, image;
};

// The analytic gradient of the full loss (targets recomputed at every perturbed point, so the
// stop-gradient and the piecewise-constant argmax are part of what is checked) against central
// differences, for every variant on an MLP and on the MinAtar-style conv net.
class DqnFullLossGradient : public ::testing::TestWithParam<Variant> {};

TEST_P(DqnFullLossGradient, MatchesFiniteDifferences) {
  const Variant v = GetParam();
  DqnSettings s;
  s.double_q = v.double_q;
  s.dueling = v.dueling;
  s.gamma = 0.95;
  QNetworkSpec n = mlp_spec(6, 3, {5}, v.dueling);
  if (v.image) {
    n.obs_shape = {2, 4, 3};  // C, H, W: conv 3x3 of 3 filters -> 3 x 2 x 1, then FC 5
    n.conv_channels = 3;
  }
  const int dim = v.image ? 24 : 6;
  Rng rng(11);
  DqnCore<double> core(s, n, 7, rng);
  // A target net different from the online one (as it is between two copies).
  Rng perturb(12);
  for (Eigen::Index i = 0; i < core.target().net().params().size(); ++i)
    core.target().net().params()(i) += 0.3 * perturb.normal();
  const TinyBatch b = random_batch(dim, 3, 7, 13);
  core.loss_and_gradient(b.view());
  const Eigen::VectorXd analytic = core.online().net().grads();
  Eigen::VectorXd& theta = core.online().net().params();
  const Eigen::VectorXd numeric = numeric_gradient(theta, [&] { return core.loss_and_gradient(b.view()); });
  ASSERT_EQ(analytic.size(), numeric.size());
  ASSERT_GT(analytic.norm(), 1e-3) << "a vanishing gradient would make the comparison empty";
  expect_gradients_close(analytic, numeric, "online network parameters");
}

INSTANTIATE_TEST_SUITE_P(AllVariants, DqnFullLossGradient,
                         ::testing::Values(Variant{false, false, false}, Variant{true, false, false},
                                           Variant{false, true, false}, Variant{true, true, false},
                                           Variant{false, false, true}, Variant{true, true, true}),
                         [](const auto& info) {
                           const Variant& v = info.param;
                           return std::string(v.double_q ? "Double" : "Plain") + (v.dueling ? "Dueling" : "Head") +
                                  (v.image ? "Conv" : "Mlp");
                         });

}  // namespace
}  // namespace rlrepro::algos
