// Each SAC loss and gradient on tiny double-precision batches: values against an independent
// re-derivation of the paper's formulas from the networks' raw outputs, gradients against central
// finite differences.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "algos/agent.hpp"
#include "algos/common/input_gradient.hpp"
#include "algos/sac/sac_core.hpp"
#include "distributions/standard_normal.hpp"
#include "nn/init.hpp"
#include "support.hpp"

namespace rlrepro::algos {
namespace {

using testing::expect_gradients_close;
using testing::numeric_gradient;
using testing::tiny_batch;
using testing::tiny_settings;

constexpr int kObs = 3, kAct = 2, kB = 6;

// The policy's sample recomputed from its network output, as the course project's eqs. 19-21 and
// the tanh change of variables define it: u = mean + exp(clamp(ls)) eps, a = tanh(u),
// log pi = sum_i [-eps_i^2/2 - ls_i - log(2 pi)/2 - log(1 - tanh(u_i)^2)].
struct IndependentSample {
  Eigen::MatrixXd action;
  Eigen::RowVectorXd logp;
};
IndependentSample independent_sample(SquashedGaussianPolicy<double>& pi, const Eigen::MatrixXd& obs, Rng rng) {
  auto ws = pi.net().make_workspace(int(obs.cols()));
  const Eigen::MatrixXd out = pi.net().forward(obs, ws);
  Eigen::MatrixXd eps(kAct, obs.cols());
  dist::fill_standard_normal<double>(rng, eps);  // the documented draw order
  IndependentSample s{Eigen::MatrixXd(kAct, obs.cols()), Eigen::RowVectorXd::Zero(obs.cols())};
  for (Eigen::Index b = 0; b < obs.cols(); ++b)
    for (int i = 0; i < kAct; ++i) {
      const double ls = std::clamp(out(kAct + i, b), -20.0, 2.0);
      const double u = out(i, b) + std::exp(ls) * eps(i, b);
      s.action(i, b) = std::tanh(u);
      s.logp(b) += -0.5 * eps(i, b) * eps(i, b) - ls - 0.5 * std::log(2 * M_PI) -
                   std::log(1 - std::tanh(u) * std::tanh(u));
    }
  return s;
}

Eigen::RowVectorXd q_values(nn::Sequential<double>& net, const Eigen::MatrixXd& obs, const Eigen::MatrixXd& act) {
  Eigen::MatrixXd in(obs.rows() + act.rows(), obs.cols());
  in << obs, act;
  auto ws = net.make_workspace(int(obs.cols()));
  return net.forward(in, ws);
}

// Makes target critic 2 differ from critic 2 so the minimum has something to choose.
void perturb(nn::Sequential<double>& net, uint64_t seed, double scale) {
  Rng rng(seed);
  for (Eigen::Index i = 0; i < net.params().size(); ++i) net.params()(i) += rng.normal(0, scale);
}

TEST(SacLosses, V2TargetIsMinOfTargetCriticsMinusEntropyTermAndStopsOnlyAtTermination) {
  SacSettings s = tiny_settings();
  s.auto_alpha = false;
  s.alpha = 0.3;
  Rng init(1);
  SacCore<double> core(s, kObs, kAct, kB, init);
  perturb(core.target_critic(0).net(), 5, 0.3);
  perturb(core.target_critic(1).net(), 6, 0.3);
  const auto batch = tiny_batch(kObs, kAct, kB, 2);
  const auto next = independent_sample(core.policy(), batch.next_obs, Rng(7));
  {
    // Shift target critic 2's output bias (the last parameter) by the median of Qbar_2 - Qbar_1, so
    // that the minimum picks each critic for half of the samples.
    const Eigen::RowVectorXd d = q_values(core.target_critic(1).net(), batch.next_obs, next.action) -
                                 q_values(core.target_critic(0).net(), batch.next_obs, next.action);
    std::vector<double> sorted(d.data(), d.data() + kB);
    std::sort(sorted.begin(), sorted.end());
    auto& p = core.target_critic(1).net().params();
    p(p.size() - 1) -= (sorted[2] + sorted[3]) / 2;
  }
  Rng noise(7);
  core.compute_q_target(batch.view(), noise);

  const Eigen::RowVectorXd q1 = q_values(core.target_critic(0).net(), batch.next_obs, next.action);
  const Eigen::RowVectorXd q2 = q_values(core.target_critic(1).net(), batch.next_obs, next.action);
  int picked_second = 0;
  for (int b = 0; b < kB; ++b) {
    const double soft_v = std::min(q1(b), q2(b)) - 0.3 * next.logp(b);
    const double expected = batch.terminated(b) ? batch.reward(b) : batch.reward(b) + 0.99 * soft_v;
    EXPECT_NEAR(core.q_target_values()(b), expected, 1e-12) << "sample " << b;
    picked_second += q2(b) < q1(b);
  }
  EXPECT_GT(picked_second, 0);  // the minimum really chose between the two
  EXPECT_LT(picked_second, kB);
}

TEST(SacLosses, SingleCriticTargetUsesThatCriticAlone) {
  SacSettings s = tiny_settings();
  s.twin_q = false;
  s.auto_alpha = false;
  s.alpha = 0.2;
  Rng init(1);
  SacCore<double> core(s, kObs, kAct, kB, init);
  ASSERT_EQ(core.critic_count(), 1);
  perturb(core.target_critic(0).net(), 5, 0.3);
  const auto batch = tiny_batch(kObs, kAct, kB, 2);
  Rng noise(7);
  core.compute_q_target(batch.view(), noise);
  const auto next = independent_sample(core.policy(), batch.next_obs, Rng(7));
  const Eigen::RowVectorXd q1 = q_values(core.target_critic(0).net(), batch.next_obs, next.action);
  for (int b = 0; b < kB; ++b) {
    const double expected = batch.reward(b) + 0.99 * (1 - batch.terminated(b)) * (q1(b) - 0.2 * next.logp(b));
    EXPECT_NEAR(core.q_target_values()(b), expected, 1e-12);
  }
}

TEST(SacLosses, CriticLossIsWeightedHalfSquaredErrorAndItsGradientMatchesFiniteDifferences) {
  SacSettings s = tiny_settings();
  Rng init(3);
  SacCore<double> core(s, kObs, kAct, kB, init);
  auto batch = tiny_batch(kObs, kAct, kB, 4);
  batch.weight << 0.2, 1.0, 0.7, 0.05, 0.9, 0.4;  // PER importance weights
  Rng noise(9);
  core.compute_q_target(batch.view(), noise);
  const Eigen::RowVectorXd y = core.q_target_values().head(kB);
  const double loss = core.critic_loss_and_grad(batch.view());
  double expected = 0;
  for (int l = 0; l < 2; ++l) {
    const Eigen::RowVectorXd q = q_values(core.critic(l).net(), batch.obs, batch.action);
    for (int b = 0; b < kB; ++b) expected += batch.weight(b) * 0.5 * (q(b) - y(b)) * (q(b) - y(b)) / kB;
  }
  EXPECT_NEAR(loss, expected, 1e-12);
  for (int l = 0; l < 2; ++l) {
    const Eigen::VectorXd analytic = core.critic(l).net().grads();
    auto& p = core.critic(l).net().params();
    const Eigen::VectorXd numeric = numeric_gradient(p, [&] { return core.critic_loss_and_grad(batch.view()); });
    expect_gradients_close(analytic, numeric, l == 0 ? "critic 1" : "critic 2");
  }
}

TEST(SacLosses, ActorLossValueAndGradientThroughTheMinCritic) {
  SacSettings s = tiny_settings();
  s.auto_alpha = false;
  s.alpha = 0.25;
  Rng init(5);
  SacCore<double> core(s, kObs, kAct, kB, init);
  perturb(core.critic(1).net(), 12, 0.3);
  const auto batch = tiny_batch(kObs, kAct, kB, 6);
  const Rng noise(21);
  Rng n0 = noise;
  const Eigen::VectorXd critic_grads_before = core.critic(0).net().grads();
  const double loss = core.actor_loss_and_grad(batch.view(), n0);
  const auto pi = independent_sample(core.policy(), batch.obs, noise);
  const Eigen::RowVectorXd q1 = q_values(core.critic(0).net(), batch.obs, pi.action);
  const Eigen::RowVectorXd q2 = q_values(core.critic(1).net(), batch.obs, pi.action);
  double expected = 0;
  for (int b = 0; b < kB; ++b) expected += (0.25 * pi.logp(b) - std::min(q1(b), q2(b))) / kB;  // eq. 21 with min Q
  EXPECT_NEAR(loss, expected, 1e-12);
  // The actor's loss leaves the critics' gradient buffers alone.
  EXPECT_EQ(core.critic(0).net().grads(), critic_grads_before);

  const Eigen::VectorXd analytic = core.policy().net().grads();
  auto& p = core.policy().net().params();
  const Eigen::VectorXd numeric = numeric_gradient(p, [&] {
    Rng n = noise;  // the same eps: the reparameterised (path) derivative
    return core.actor_loss_and_grad(batch.view(), n);
  });
  expect_gradients_close(analytic, numeric, "actor");
}

TEST(SacLosses, TemperatureLossOfEq22AndItsGradientInLogAlpha) {
  for (const AlphaLoss form : {AlphaLoss::Alpha, AlphaLoss::LogAlpha}) {
    SacSettings s = tiny_settings();
    s.alpha_loss = form;
    s.initial_alpha = 0.7;
    Rng init(8);
    SacCore<double> core(s, kObs, kAct, kB, init);
    const auto batch = tiny_batch(kObs, kAct, kB, 3);
    Rng noise(4);
    core.actor_loss_and_grad(batch.view(), noise);
    const auto pi = independent_sample(core.policy(), batch.obs, Rng(4));
    const double h0 = -double(kAct);  // target entropy -|A|
    const double m = (-pi.logp.array() - h0).mean();
    const double loss = core.alpha_loss_and_grad();
    EXPECT_NEAR(loss, form == AlphaLoss::Alpha ? 0.7 * m : std::log(0.7) * m, 1e-12) << static_cast<int>(form);
    const double analytic = core.log_alpha_grad();
    Eigen::Matrix<double, 1, 1> x;
    x(0) = core.log_alpha();
    const Eigen::VectorXd numeric = numeric_gradient(x, [&] {
      core.log_alpha() = x(0);
      return double(core.alpha_loss_and_grad());
    });
    EXPECT_NEAR(analytic, numeric(0), 1e-8) << static_cast<int>(form);
  }
}

TEST(SacLosses, V1ValueTargetLossAndQTarget) {
  SacSettings s = tiny_settings(SacVariant::V1);
  s.auto_alpha = false;
  s.alpha = 0.2;
  Rng init(10);
  SacCore<double> core(s, kObs, kAct, kB, init);
  perturb(core.critic(1).net(), 3, 0.3);
  perturb(core.target_value(), 4, 0.3);
  const auto batch = tiny_batch(kObs, kAct, kB, 11);
  Rng noise(2);
  core.actor_loss_and_grad(batch.view(), noise);
  const double loss = core.value_target_and_loss_grad(batch.view());
  // EAC replication eq. 4 with the minimum of the two Qs (Haarnoja 2018a Sec. 4.2).
  const auto pi = independent_sample(core.policy(), batch.obs, Rng(2));
  const Eigen::RowVectorXd q1 = q_values(core.critic(0).net(), batch.obs, pi.action);
  const Eigen::RowVectorXd q2 = q_values(core.critic(1).net(), batch.obs, pi.action);
  auto ws = core.value().make_workspace(kB);
  const Eigen::RowVectorXd v = core.value().forward(batch.obs, ws);
  double expected = 0;
  for (int b = 0; b < kB; ++b) {
    const double target = std::min(q1(b), q2(b)) - 0.2 * pi.logp(b);
    expected += 0.5 * (v(b) - target) * (v(b) - target) / kB;
  }
  EXPECT_NEAR(loss, expected, 1e-12);
  const Eigen::VectorXd analytic = core.value().grads();
  auto& p = core.value().params();
  const Eigen::VectorXd numeric = numeric_gradient(p, [&] { return core.value_target_and_loss_grad(batch.view()); });
  expect_gradients_close(analytic, numeric, "value network");

  // EAC eq. 5: Qhat = r + gamma (1 - terminated) Vbar(s').
  core.compute_v1_q_target(batch.view());
  auto wst = core.target_value().make_workspace(kB);
  const Eigen::RowVectorXd vbar = core.target_value().forward(batch.next_obs, wst);
  for (int b = 0; b < kB; ++b)
    EXPECT_NEAR(core.q_target_values()(b), batch.reward(b) + 0.99 * (1 - batch.terminated(b)) * vbar(b), 1e-12);
}

TEST(SacLosses, PerPrioritiesAreTheMeanAbsoluteTdErrorOverTheTwoCritics) {
  for (const PerTdTarget mode : {PerTdTarget::PerCritic, PerTdTarget::Min}) {
    SacSettings s = tiny_settings();
    s.auto_alpha = false;
    s.alpha = 0.2;
    s.per_td_target = mode;
    Rng init(13);
    SacCore<double> core(s, kObs, kAct, kB, init);
    perturb(core.target_critic(1).net(), 9, 0.4);
    const auto batch = tiny_batch(kObs, kAct, kB, 14);
    Rng noise(15);
    core.compute_q_target(batch.view(), noise);
    core.critic_loss_and_grad(batch.view());
    const auto next = independent_sample(core.policy(), batch.next_obs, Rng(15));
    Eigen::RowVectorXd qbar[2] = {q_values(core.target_critic(0).net(), batch.next_obs, next.action),
                                  q_values(core.target_critic(1).net(), batch.next_obs, next.action)};
    Eigen::RowVectorXd q[2] = {q_values(core.critic(0).net(), batch.obs, batch.action),
                               q_values(core.critic(1).net(), batch.obs, batch.action)};
    for (int b = 0; b < kB; ++b) {
      const double bootstrap = 0.99 * (1 - batch.terminated(b));
      double p = 0;
      for (int l = 0; l < 2; ++l) {
        // eq. 23: critic l against r + gamma (Qbar_l(s', a') - alpha log pi(a'|s')) ...
        const double own = batch.reward(b) + bootstrap * (qbar[l](b) - 0.2 * next.logp(b));
        // ... or against the shared target with min over critics.
        const double shared = batch.reward(b) + bootstrap * (std::min(qbar[0](b), qbar[1](b)) - 0.2 * next.logp(b));
        p += 0.5 * std::abs(q[l](b) - (mode == PerTdTarget::PerCritic ? own : shared));
      }
      EXPECT_NEAR(core.priorities()[b], p, 1e-12) << static_cast<int>(mode) << " sample " << b;
    }
  }
}

TEST(SacLosses, InputGradientMatchesFiniteDifferencesAndLeavesParameterGradientsAlone) {
  Rng rng(17);
  auto net = nn::make_mlp<double>(5, {4, 3}, 2, nn::Activation::ReLU, nn::Activation::Tanh);
  nn::init_pytorch_default(net, rng);
  Eigen::MatrixXd x(5, 4), dy(2, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = rng.normal();
  for (Eigen::Index i = 0; i < dy.size(); ++i) dy(i) = rng.normal();
  auto ws = net.make_workspace(4);
  net.forward(x, ws);
  net.grads().setConstant(0.5);
  Eigen::MatrixXd dx(3, 4);  // rows 2..4 of the input only
  input_gradient<double>(net, ws, dy, dx, 2);
  EXPECT_TRUE((net.grads().array() == 0.5).all());
  const Eigen::VectorXd numeric = numeric_gradient(x, [&] {
    auto w = net.make_workspace(4);
    return (net.forward(x, w).array() * dy.array()).sum();  // L = <y, dy>, so dL/dx = J^T dy
  });
  const Eigen::MatrixXd full = Eigen::Map<const Eigen::MatrixXd>(numeric.data(), 5, 4);
  const Eigen::MatrixXd expected = full.bottomRows(3);
  expect_gradients_close(Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size()),
                         Eigen::Map<const Eigen::VectorXd>(expected.data(), expected.size()), "input gradient");
}

TEST(SacLosses, UpdateAppliesPolyakToTheTargetsAndTracksTheStatistics) {
  SacSettings s = tiny_settings();
  Rng init(19);
  SacCore<double> core(s, kObs, kAct, kB, init);
  const auto batch = tiny_batch(kObs, kAct, kB, 20);
  const Eigen::VectorXd target_before = core.target_critic(0).net().params();
  const double alpha_before = core.alpha();
  Rng noise(3);
  SacUpdateStats st;
  core.update(batch.view(), noise, st);
  const Eigen::VectorXd& critic_after = core.critic(0).net().params();
  // Algorithm 1 line 13 with tau = 0.005.
  const Eigen::VectorXd expected = target_before * (1 - 0.005) + 0.005 * critic_after;
  EXPECT_LT((core.target_critic(0).net().params() - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NE(core.target_critic(0).net().params(), target_before);
  EXPECT_EQ(st.alpha, alpha_before);  // the temperature in force during the update
  EXPECT_NE(core.alpha(), alpha_before);
  EXPECT_GE(st.td_error_max, st.td_error_mean);
  EXPECT_TRUE(std::isfinite(st.q_mean) && std::isfinite(st.entropy));
}

TEST(SacLosses, NonFiniteLossIsADivergenceNamingIt) {
  SacSettings s = tiny_settings();
  Rng init(21);
  SacCore<double> core(s, kObs, kAct, kB, init);
  core.critic(0).net().params()(0) = std::nan("");
  const auto batch = tiny_batch(kObs, kAct, kB, 22);
  Rng noise(1);
  SacUpdateStats st;
  try {
    core.update(batch.view(), noise, st);
    FAIL() << "expected a DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.quantity, "critic loss");
  }
}

TEST(SacLosses, UpdateCostCountsEveryGemm) {
  SacSettings s = tiny_settings();  // hidden 5,4; obs 3, act 2, B 6
  Rng init(1);
  SacCore<double> core(s, kObs, kAct, kB, init);
  // Hand count, 2 m n k per GEMM, per sample then times B = 6:
  //   policy 3-5-4-4 forward: 2 (15 + 20 + 16) = 102; critic 5-5-4-1 forward: 2 (25 + 20 + 4) = 98.
  //   policy backward: dW of every layer (102) + dx above layer 0: 2 (20 + 16) = 72.
  //   critic backward: dW (98) + dx above layer 0: 2 (20 + 4) = 48; action rows of layer 0: 2 * 2 * 5 = 20.
  // v2: pi(s') 102 + 2 targets 196 + 2 critics (98 + 98 + 48) + pi(s) 102 + 2 critic forwards 196
  //     + one dQ/da pass (48 + 20: each sample goes through the critic that is its minimum)
  //     + policy backward 174 = 102 + 196 + 488 + 102 + 196 + 68 + 174 = 1326 per sample.
  EXPECT_DOUBLE_EQ(core.update_cost(kB).flops(), 1326.0 * kB);
}

}  // namespace
}  // namespace rlrepro::algos
