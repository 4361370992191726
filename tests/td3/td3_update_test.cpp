// TD3's update on tiny double batches: the clipped double-Q target with target policy smoothing
// against hand-computed numbers, the smoothing noise draw, the policy delay and the order of the
// critic and actor steps, gradients against central finite differences, divergence detection.
#include <cmath>

#include <gtest/gtest.h>

#include "algos/agent.hpp"
#include "algos/ddpg_td3/deterministic_core.hpp"
#include "support.hpp"

namespace rlrepro::algos {
namespace {

using testing::expect_gradients_close;
using testing::independent_forward;
using testing::independent_q;
using testing::numeric_gradient;
using testing::perturb;
using testing::tiny;
using testing::tiny_batch;

TEST(Td3Target, MinOfTwoTargetCriticsWithSmoothingNoiseMatchesAHandComputedBatch) {
  // obs 1, action 1, one hidden unit everywhere, weights set by hand (flat layout per Linear:
  // W column-major, then b):
  //   target actor     pi'(s) = tanh(relu(1 s + 0) 1 + 0) = tanh(s) for s > 0
  //   target critic 1  Q1'(s, a) = relu(s + a) + 0
  //   target critic 2  Q2'(s, a) = relu(2 s - a) + 0.5
  DeterministicSettings s = DeterministicSettings::td3();
  s.actor_hidden = {1};
  s.critic_hidden = {1};
  s.batch_size = 3;
  Rng init(1);
  DeterministicCore<double> core(s, 1, 1, 3, init);
  core.target_actor().net().params() << 1, 0, 1, 0;
  core.target_critic(0).head().params() << 1, 1, 0, 1, 0;
  core.target_critic(1).head().params() << 2, -1, 0, 1, 0.5;
  testing::TinyBatch b;
  b.obs = Eigen::MatrixXd::Zero(1, 3);
  b.action = Eigen::MatrixXd::Zero(1, 3);
  b.next_obs.resize(1, 3);
  b.next_obs << 0.5, 2.0, 0.5;
  b.reward.resize(3);
  b.reward << 1.0, -0.5, 2.0;
  b.terminated.resize(3);
  b.terminated << 0, 0, 1;
  core.target_noise().leftCols(3) << 0.3, 0.2, 0.0;  // fixed smoothing noise
  core.compute_target(b.view());
  // Sample 1: a' = tanh(0.5) + 0.3 = 0.7621 (inside the box); Q1' = 0.5 + 0.7621 = 1.2621,
  //   Q2' = 2 (0.5) - 0.7621 + 0.5 = 1.2 - tanh(0.5) = 0.7379 -> min = Q2'; y = 1 + 0.99 (1.2 - tanh 0.5).
  // Sample 2: a' = tanh(2) + 0.2 = 1.164 -> clipped to 1; Q1' = 3, Q2' = relu(4 - 1) + 0.5 = 3.5
  //   -> min = Q1' = 3; y = -0.5 + 0.99 * 3 = 2.47.
  // Sample 3: terminated, y = r = 2.
  EXPECT_NEAR(core.target_actions()(0, 0), std::tanh(0.5) + 0.3, 1e-15);
  EXPECT_EQ(core.target_actions()(0, 1), 1.0);
  EXPECT_NEAR(core.q_target_values()(0), 1.0 + 0.99 * (1.2 - std::tanh(0.5)), 1e-14);
  EXPECT_NEAR(core.q_target_values()(1), 2.47, 1e-14);
  EXPECT_EQ(core.q_target_values()(2), 2.0);
}

TEST(Td3Target, SmoothingNoiseIsClippedGaussianDrawnSampleBySample) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  s.target_noise = 0.4;  // large enough that the clip at 0.5 is hit often
  Rng init(2);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  Rng noise(11), copy(11);
  core.draw_target_noise(6, noise);
  int clipped = 0;
  for (int b = 0; b < 6; ++b)
    for (int i = 0; i < 2; ++i) {
      const double raw = 0.4 * copy.normal();
      EXPECT_EQ(core.target_noise()(i, b), std::clamp(raw, -0.5, 0.5));
      clipped += std::abs(raw) > 0.5;
    }
  EXPECT_GT(clipped, 0);
  // DDPG: no smoothing, and no draw from the rng.
  DeterministicSettings d = tiny(DeterministicSettings::our_ddpg());
  DeterministicCore<double> ddpg(d, 3, 2, 6, init);
  Rng n2(11);
  ddpg.draw_target_noise(6, n2);
  EXPECT_TRUE((ddpg.target_noise().leftCols(6).array() == 0).all());
  EXPECT_EQ(n2.state(), Rng(11).state());
}

TEST(Td3Target, RandomNetworksAgreeWithAnIndependentForward) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(3);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  perturb(core.target_actor().net(), 4, 0.5);
  perturb(core.target_critic(1).head(), 5, 0.3);
  const auto b = tiny_batch(3, 2, 6, 6);
  Rng noise(7);
  core.draw_target_noise(6, noise);
  core.compute_target(b.view());
  const Eigen::MatrixXd eps = core.target_noise().leftCols(6);
  const Eigen::MatrixXd a = (independent_forward(core.target_actor().net(), b.next_obs) + eps).cwiseMax(-1.0).cwiseMin(1.0);
  const Eigen::RowVectorXd q1 = independent_q(core.target_critic(0), b.next_obs, a);
  const Eigen::RowVectorXd q2 = independent_q(core.target_critic(1), b.next_obs, a);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(core.q_target_values()(i), b.reward(i) + 0.99 * (1 - b.terminated(i)) * std::min(q1(i), q2(i)), 1e-12);
}

TEST(Td3Update, ActorAndTargetsUpdateOnlyEverySecondCriticUpdate) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(8);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  const auto b = tiny_batch(3, 2, 6, 9);
  Rng noise(10);
  DeterministicUpdateStats st;
  Eigen::VectorXd actor = core.actor().net().params(), actor_t = core.target_actor().net().params();
  Eigen::VectorXd q1 = core.critic(0).head().params(), q1_t = core.target_critic(0).head().params();
  Eigen::VectorXd q2_t = core.target_critic(1).head().params();
  for (int k = 1; k <= 4; ++k) {
    core.update(b.view(), noise, st);
    EXPECT_NE(core.critic(0).head().params(), q1) << "update " << k;  // critics step every time
    q1 = core.critic(0).head().params();
    const bool delayed = k % 2 == 0;
    EXPECT_EQ(st.actor_updated, delayed) << "update " << k;
    if (!delayed) {
      EXPECT_EQ(core.actor().net().params(), actor) << "update " << k;
      EXPECT_EQ(core.target_actor().net().params(), actor_t) << "update " << k;
      EXPECT_EQ(core.target_critic(0).head().params(), q1_t) << "update " << k;
      EXPECT_EQ(core.target_critic(1).head().params(), q2_t) << "update " << k;
    } else {
      EXPECT_NE(core.actor().net().params(), actor);
      // Polyak with tau = 0.005, from the targets as they were two updates ago.
      const double tau = 0.005;
      EXPECT_LT((core.target_actor().net().params() - (actor_t * (1 - tau) + tau * core.actor().net().params()))
                    .cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((core.target_critic(0).head().params() - (q1_t * (1 - tau) + tau * q1)).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((core.target_critic(1).head().params() - (q2_t * (1 - tau) + tau * core.critic(1).head().params()))
                    .cwiseAbs().maxCoeff(), 1e-15);
      actor = core.actor().net().params();
      actor_t = core.target_actor().net().params();
      q1_t = core.target_critic(0).head().params();
      q2_t = core.target_critic(1).head().params();
    }
  }
  EXPECT_EQ(core.critic_updates(), 4);
  EXPECT_EQ(core.actor_updates(), 2);
}

TEST(Td3Update, ActorLossUsesTheCriticAsJustUpdated) {
  // sfujim TD3.train: critic_optimizer.step() runs before actor_loss = -Q1(s, pi(s)).mean().
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  s.policy_delay = 1;
  Rng init(12);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  const auto b = tiny_batch(3, 2, 6, 13);
  const Eigen::VectorXd actor_before = core.actor().net().params();
  Rng noise(14);
  DeterministicUpdateStats st;
  core.update(b.view(), noise, st);
  ASSERT_TRUE(st.actor_updated);
  nn::Sequential<double> old_actor = core.actor().net();
  old_actor.params() = actor_before;
  const Eigen::RowVectorXd q = independent_q(core.critic(0), b.obs, independent_forward(old_actor, b.obs));
  EXPECT_NEAR(st.actor_loss, -q.mean(), 1e-12);
}

TEST(Td3Gradients, CriticLossIsSumOfMseAndItsGradientMatchesFiniteDifferences) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(15);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  const auto b = tiny_batch(3, 2, 6, 16);
  Rng noise(17);
  core.draw_target_noise(6, noise);
  core.compute_target(b.view());
  const Eigen::RowVectorXd y = core.q_target_values().head(6);
  const double loss = core.critic_loss_and_grad(b.view());
  double expected = 0;
  for (int l = 0; l < 2; ++l) expected += (independent_q(core.critic(l), b.obs, b.action) - y).squaredNorm() / 6;
  EXPECT_NEAR(loss, expected, 1e-12);
  for (int l = 0; l < 2; ++l) {
    const Eigen::VectorXd analytic = core.critic(l).head().grads();
    auto& p = core.critic(l).head().params();
    const Eigen::VectorXd numeric = numeric_gradient(p, [&] { return core.critic_loss_and_grad(b.view()); });
    expect_gradients_close(analytic, numeric, l == 0 ? "critic 1" : "critic 2");
  }
}

TEST(Td3Gradients, ActorGradientThroughTheCriticsActionInputMatchesFiniteDifferences) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(18);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  perturb(core.actor().net(), 19, 0.3);
  const auto b = tiny_batch(3, 2, 6, 20);
  const Eigen::VectorXd critic_grads = core.critic(0).head().grads();
  const double loss = core.actor_loss_and_grad(b.view());
  EXPECT_NEAR(loss, -independent_q(core.critic(0), b.obs, independent_forward(core.actor().net(), b.obs)).mean(), 1e-12);
  EXPECT_EQ(core.critic(0).head().grads(), critic_grads);  // the actor's loss leaves the critic's gradients alone
  const Eigen::VectorXd analytic = core.actor().net().grads();
  auto& p = core.actor().net().params();
  const Eigen::VectorXd numeric = numeric_gradient(p, [&] { return core.actor_loss_and_grad(b.view()); });
  expect_gradients_close(analytic, numeric, "actor");
}

TEST(Td3Update, StatisticsDescribeTheCriticsOnTheBatch) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(21);
  DeterministicCore<double> core(s, 3, 2, 6, init);
  const auto b = tiny_batch(3, 2, 6, 22);
  DeterministicCore<double> twin = core;  // the same networks, to recompute the pre-step values
  Rng noise(23), noise_copy(23);
  DeterministicUpdateStats st;
  core.update(b.view(), noise, st);
  twin.draw_target_noise(6, noise_copy);
  twin.compute_target(b.view());
  const Eigen::RowVectorXd y = twin.q_target_values().head(6);
  const Eigen::RowVectorXd q1 = independent_q(twin.critic(0), b.obs, b.action);
  const Eigen::RowVectorXd q2 = independent_q(twin.critic(1), b.obs, b.action);
  const Eigen::RowVectorXd td = ((q1 - y).cwiseAbs() + (q2 - y).cwiseAbs()) / 2;
  EXPECT_NEAR(st.q_mean, (q1.sum() + q2.sum()) / 12, 1e-12);
  EXPECT_NEAR(st.td_error_mean, td.mean(), 1e-12);
  EXPECT_NEAR(st.td_error_max, td.maxCoeff(), 1e-12);
  EXPECT_NEAR(st.critic_loss, (q1 - y).squaredNorm() / 6 + (q2 - y).squaredNorm() / 6, 1e-12);
}

TEST(Td3Update, NonFiniteLossOrParameterIsADivergenceNamingIt) {
  DeterministicSettings s = tiny(DeterministicSettings::td3());
  Rng init(24);
  const auto b = tiny_batch(3, 2, 6, 25);
  {
    DeterministicCore<double> core(s, 3, 2, 6, init);
    core.critic(1).head().params()(0) = std::nan("");
    Rng noise(1);
    DeterministicUpdateStats st;
    try {
      core.update(b.view(), noise, st);
      FAIL() << "expected a DivergenceError";
    } catch (const DivergenceError& e) {
      EXPECT_EQ(e.quantity, "critic loss");
    }
  }
  {
    DeterministicCore<double> core(s, 3, 2, 6, init);
    core.actor().net().params()(0) = std::numeric_limits<double>::infinity();
    Rng noise(1);
    DeterministicUpdateStats st;
    try {
      core.update(b.view(), noise, st);  // first update: no actor step, the parameter check catches it
      FAIL() << "expected a DivergenceError";
    } catch (const DivergenceError& e) {
      EXPECT_EQ(e.quantity, "actor parameters");
    }
  }
}

TEST(Td3Settings, BadValuesNameTheKey) {
  DeterministicSettings s = DeterministicSettings::td3();
  s.policy_delay = 0;
  try {
    s.validate("td3");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("policy_delay"), std::string::npos) << e.what();
  }
  ParamSet named("td3");
  s = DeterministicSettings::td3();
  s.bind(named);
  EXPECT_THROW(named.set("exploration", "pink"), Error);  // a mode outside the choice never reaches validate
  s = DeterministicSettings::td3();
  s.critic_action_layer = 3;
  EXPECT_THROW(s.validate("td3"), Error);
}

}  // namespace
}  // namespace rlrepro::algos
