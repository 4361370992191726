// Finite-difference checks (double) of SPAC's three gradients in spac_core.cpp: the V loss (eq. V)
// w.r.t. V's parameters, the Q loss (eq. Q) w.r.t. Q's, and the actor surrogate (eq. P: the
// likelihood-ratio term plus the sparse Tsallis regulariser, or SAC's Shannon term inside the
// advantage) w.r.t. the policy's, for the Gaussian and the mixture policy, every baseline and both
// regularisers. The independent computation is a central difference of
// each loss re-evaluated by forward passes only; also the Q target against its formula.
#include <string>

#include <gtest/gtest.h>

#include "algos/spac/spac_core.hpp"
#include "core/param_set.hpp"
#include "core/rng.hpp"
#include "tests/support/gradcheck.hpp"

namespace rlrepro::algos {
namespace {

using rlrepro::testing::expect_gradients_close;
using rlrepro::testing::numeric_gradient;

struct Tiny : rlrepro::testing::RandomTransitions {
  SpacBatch<double> view() const { return {obs, action, next_obs, reward, terminated}; }
};

Tiny tiny(int obs_dim, int act_dim, int B, uint64_t seed) {
  return {rlrepro::testing::random_transitions(obs_dim, act_dim, B, seed)};
}

SpacSettings small(const std::string& policy, const std::string& baseline, const std::string& regularizer) {
  SpacSettings s;
  ParamSet ps;  // the modes parsed from their names, as a TOML file or --set gives them
  s.bind(ps);
  ps.set("policy", policy);
  ps.set("regularizer", regularizer);
  ps.set("baseline", baseline);
  s.components = 3;
  s.hidden = {6, 5};
  s.alpha = 0.7;  // large enough that the regulariser's gradient is not negligible beside the score term
  return s;
}

class SpacLosses : public ::testing::TestWithParam<std::tuple<const char*, const char*, const char*>> {};

TEST_P(SpacLosses, GradientsMatchFiniteDifferences) {
  const auto [policy, baseline, regularizer] = GetParam();
  const int obs_dim = 3, act_dim = 2, B = 7;
  Rng init(11);
  SpacCore<double> core(small(policy, baseline, regularizer), obs_dim, act_dim, B, init);
  const Tiny t = tiny(obs_dim, act_dim, B, 5);
  const auto b = t.view();
  Rng noise(3);
  core.sample_actions(b, noise);

  core.value_loss_and_grad(b);
  const Eigen::VectorXd v_grad = core.value().grads();
  const Eigen::VectorXd v_num = numeric_gradient(core.value().params(), [&] { return core.value_loss_and_grad(b); });
  expect_gradients_close(v_grad, v_num, "V loss");
  core.value_loss_and_grad(b);  // restores V(s) of the unperturbed network for the baseline

  core.actor_loss_and_grad(b);
  const Eigen::VectorXd pi_grad = core.policy().net().grads();
  EXPECT_GT(pi_grad.norm(), 1e-3);
  const Eigen::VectorXd pi_num = numeric_gradient(core.policy().net().params(), [&] { return core.actor_surrogate(b); });
  expect_gradients_close(pi_grad, pi_num, "actor surrogate");

  core.compute_q_target(b);
  Eigen::RowVectorXd vbar(B);
  {
    auto ws = core.target_value().make_workspace(B);
    vbar = core.target_value().forward(t.next_obs, ws);
  }
  for (int i = 0; i < B; ++i)
    EXPECT_NEAR(core.q_target_values()(i), t.reward(i) + 0.99 * (1 - t.terminated(i)) * vbar(i), 1e-12);
  core.critic_loss_and_grad(b);
  const Eigen::VectorXd q_grad = core.critic().net().grads();
  const Eigen::VectorXd q_num = numeric_gradient(core.critic().net().params(), [&] { return core.critic_loss_and_grad(b); });
  expect_gradients_close(q_grad, q_num, "Q loss");
}

INSTANTIATE_TEST_SUITE_P(PoliciesAndBaselines, SpacLosses,
                         ::testing::Combine(::testing::Values("gaussian", "mixture"),
                                            ::testing::Values("value", "sample", "none"),
                                            ::testing::Values("tsallis", "shannon")));

// The Shannon variant's V target is SAC v1's: Q(s, a) - alpha log pi(a|s) of the sampled action.
TEST(SpacShannon, ValueTargetIsQMinusAlphaLogPi) {
  const int obs_dim = 3, act_dim = 2, B = 6;
  Rng init(4);
  SpacCore<double> core(small("mixture", "value", "shannon"), obs_dim, act_dim, B, init);
  const Tiny t = tiny(obs_dim, act_dim, B, 8);
  const auto b = t.view();
  Rng noise(2);
  core.sample_actions(b, noise);
  // Reproduce the sampled actions with the same noise stream to read log pi and Q independently.
  Rng again(2);
  auto pass = core.policy().make_pass(B);
  core.policy().sample(t.obs, again, pass);
  Eigen::MatrixXd clipped = pass.action.leftCols(B).cwiseMax(-1.0).cwiseMin(1.0);
  auto qp = core.critic().make_pass(B);
  const Eigen::RowVectorXd q = core.critic().forward(t.obs, clipped, qp);
  auto ws = core.value().make_workspace(B);
  const Eigen::RowVectorXd v = core.value().forward(t.obs, ws);
  double expected = 0;
  for (int i = 0; i < B; ++i) {
    const double target = q(i) - 0.7 * pass.logp(i);
    expected += 0.5 * (v(i) - target) * (v(i) - target);
  }
  EXPECT_NEAR(core.value_loss_and_grad(b), expected / B, 1e-12);
}

// The regulariser alone (zero advantage): with baseline = none and Q == 0 the surrogate is
// -alpha/2 (1 - I(s)) averaged over the batch, a pure function of the policy's closed-form E_pi[pi].
TEST(SpacRegulariser, GradientOfClosedFormMatchesFiniteDifferences) {
  for (const char* policy : {"gaussian", "mixture"}) {
    Rng init(12);
    SpacPolicy<double> pi(3, 2, std::string(policy) == "mixture" ? 3 : 0, {6, 5}, init);
    const Tiny t = tiny(3, 2, 5, 9);
    auto pass = pi.make_pass(5);
    pi.forward(t.obs, pass);
    pi.net().zero_grad();
    const Eigen::RowVectorXd zero = Eigen::RowVectorXd::Zero(5), dI = Eigen::RowVectorXd::Constant(5, 0.35 / 5);
    pi.backward(pass, zero, dI);
    const Eigen::VectorXd analytic = pi.net().grads();
    auto check = pi.make_pass(5);
    const Eigen::VectorXd numeric = numeric_gradient(pi.net().params(), [&] {
      pi.forward(t.obs, check);
      return -0.35 * (1.0 - check.pi_sq.head(5).array()).mean();
    });
    EXPECT_GT(analytic.norm(), 1e-4) << policy;
    expect_gradients_close(analytic, numeric, policy);
  }
}

}  // namespace
}  // namespace rlrepro::algos
