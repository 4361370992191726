// The critic ensemble shared by SAC, SPAC and EAC, in double, against independent computations: each
// critic's own forward pass over [obs; action] (the min and the TD loss by hand) and central finite
// differences (tests/support/gradcheck.hpp) for every gradient.
#include "algos/common/critic_ensemble.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "../support/gradcheck.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {
namespace {

using testing::expect_gradients_close;
using testing::numeric_gradient;

constexpr int kObs = 3, kAct = 2, kB = 7;

CriticEnsemble<double> make(int count, bool targets, CriticKeys keys = CriticKeys::Indexed, uint64_t seed = 5) {
  Rng init(seed);
  return CriticEnsemble<double>({.count = count, .hidden = {6, 5}, .lr = 1e-3, .targets = targets, .keys = keys},
                                kObs, kAct, kB, init);
}

Eigen::RowVectorXd q_of(const nn::Sequential<double>& net, const Eigen::MatrixXd& obs, const Eigen::MatrixXd& act) {
  Eigen::MatrixXd in(obs.rows() + act.rows(), obs.cols());
  in << obs, act;
  auto ws = net.make_workspace(int(obs.cols()));
  return net.forward(in, ws);
}

// Shifts critic 2's output bias so that its mean over the batch equals critic 1's: independently
// initialised critics differ mostly by an offset, and without this one of them is the minimum
// everywhere, which would leave the other critic's share of the min untested.
void balance(CriticEnsemble<double>& critics, const Eigen::MatrixXd& obs, const Eigen::MatrixXd& act) {
  auto& net = critics.critic(1).net();
  const auto& last = std::get<nn::Linear<double>>(net.layer(net.layer_count() - 1));
  const Eigen::Index at = &last.bias(0) - net.params().data();
  net.params()(at) += q_of(critics.critic(0).net(), obs, act).mean() - q_of(net, obs, act).mean();
}

TEST(CriticEnsemble, MinIsTheSmallestCriticAndArgminNamesIt) {
  auto critics = make(2, true);
  const auto t = testing::random_transitions(kObs, kAct, kB, 1);
  balance(critics, t.obs, t.action);
  Eigen::RowVectorXd m = Eigen::RowVectorXd::Zero(kB);
  critics.min_q(t.obs, t.action, m);
  const Eigen::RowVectorXd q0 = q_of(critics.critic(0).net(), t.obs, t.action);
  const Eigen::RowVectorXd q1 = q_of(critics.critic(1).net(), t.obs, t.action);
  int from_second = 0;
  for (int b = 0; b < kB; ++b) {
    EXPECT_EQ(m(b), std::min(q0(b), q1(b)));
    EXPECT_EQ(critics.argmin(b), q1(b) < q0(b) ? 1 : 0);
    from_second += critics.argmin(b);
  }
  // Two independently initialised critics: each is the minimum somewhere, or the test proves little.
  EXPECT_GT(from_second, 0);
  EXPECT_LT(from_second, kB);
  // Targets start as copies; their min and per-critic values come from the target networks.
  Eigen::RowVectorXd mt = Eigen::RowVectorXd::Zero(kB);
  critics.min_target_q(t.next_obs, t.action, mt);
  const Eigen::RowVectorXd t0 = q_of(critics.target(0).net(), t.next_obs, t.action);
  const Eigen::RowVectorXd t1 = q_of(critics.target(1).net(), t.next_obs, t.action);
  EXPECT_EQ(critics.target_values(0).head(kB), t0);
  EXPECT_EQ(critics.target_values(1).head(kB), t1);
  for (int b = 0; b < kB; ++b) EXPECT_EQ(mt(b), std::min(t0(b), t1(b)));
  // The passes no longer hold the minimum of the online critics: their action gradient is refused.
  Eigen::MatrixXd da(kAct, kB);
  EXPECT_THROW(critics.min_action_gradient(-1.0, da), Error);
}

// d/da of scale * sum_b min_l Q_l(s_b, a_b): each column's gradient comes from its minimum critic.
TEST(CriticEnsemble, ActionGradientThroughTheMinMatchesFiniteDifferences) {
  for (int count : {1, 2}) {
    auto critics = make(count, false);
    const auto t = testing::random_transitions(kObs, kAct, kB, 2);
    Eigen::MatrixXd action = t.action;
    if (count == 2) balance(critics, t.obs, action);
    Eigen::RowVectorXd m = Eigen::RowVectorXd::Zero(kB);
    const double scale = -1.0 / kB;
    critics.min_q(t.obs, action, m);
    int from_second = 0;
    for (int b = 0; b < kB; ++b) from_second += critics.argmin(b);
    if (count == 2) {
      EXPECT_GT(from_second, 0);
      EXPECT_LT(from_second, kB);
    }
    Eigen::MatrixXd da = Eigen::MatrixXd::Constant(kAct, kB, 99.0);  // overwritten, not accumulated
    critics.min_action_gradient(scale, da);
    auto scratch = make(count, false);  // same seed: the same critics, evaluated separately
    if (count == 2) balance(scratch, t.obs, t.action);
    const Eigen::VectorXd numeric = numeric_gradient(action, [&] {
      Eigen::RowVectorXd mm = Eigen::RowVectorXd::Zero(kB);
      scratch.min_q(t.obs, action, mm);
      return scale * mm.sum();
    });
    expect_gradients_close(Eigen::Map<const Eigen::VectorXd>(da.data(), da.size()), numeric,
                           count == 1 ? "one critic" : "min of two critics");
  }
}

TEST(CriticEnsemble, TdLossIsTheHalfSquaredErrorSummedOverCriticsWithFiniteDifferenceGradients) {
  for (bool weighted : {false, true}) {
    auto critics = make(2, false);
    const auto t = testing::random_transitions(kObs, kAct, kB, 3);
    Eigen::RowVectorXd y = t.reward;
    Eigen::RowVectorXd w(kB);
    w << 0.2, 1.0, 0.7, 0.05, 0.9, 0.4, 1.0;
    const auto loss = [&] {
      return weighted ? critics.td_loss_and_grad(t.obs, t.action, y, w) : critics.td_loss_and_grad(t.obs, t.action, y);
    };
    const double value = loss();
    double expected = 0;
    for (int l = 0; l < 2; ++l) {
      const Eigen::RowVectorXd q = q_of(critics.critic(l).net(), t.obs, t.action);
      EXPECT_EQ(critics.q_sa(l).head(kB), q);
      for (int b = 0; b < kB; ++b) expected += (weighted ? w(b) : 1.0) * 0.5 * (q(b) - y(b)) * (q(b) - y(b)) / kB;
    }
    EXPECT_NEAR(value, expected, 1e-12);
    for (int l = 0; l < 2; ++l) {
      loss();  // the gradients of the unperturbed parameters
      const Eigen::VectorXd analytic = critics.critic(l).net().grads();
      auto& p = critics.critic(l).net().params();
      expect_gradients_close(analytic, numeric_gradient(p, loss), weighted ? "weighted TD loss" : "TD loss");
    }
  }
}

TEST(CriticEnsemble, TargetsFollowByPolyakAndParametersRoundTripUnderTheirKeys) {
  auto critics = make(2, true);
  const auto t = testing::random_transitions(kObs, kAct, kB, 4);
  critics.td_loss_and_grad(t.obs, t.action, t.reward);
  const Eigen::VectorXd before = critics.target(1).net().params();
  critics.step();
  critics.soft_update_targets(0.25);
  const Eigen::VectorXd expected = 0.25 * critics.critic(1).net().params() + 0.75 * before;
  EXPECT_LT((critics.target(1).net().params() - expected).cwiseAbs().maxCoeff(), 1e-15);

  ArchiveWriter w;
  critics.save(w, "agent.x.");
  const auto r = ArchiveReader::from_bytes(w.serialize(), "test");
  // Exactly the keys SAC and EAC always wrote (impl/algos/sac/sac_core.cpp before the ensemble):
  // per critic its network, its optimiser and its target, and nothing else.
  const std::vector<std::string> stems = {"agent.x.q0.", "agent.x.q0_opt", "agent.x.q0_target.",
                                          "agent.x.q1.", "agent.x.q1_opt", "agent.x.q1_target."};
  for (const auto& stem : stems) {
    bool found = false;
    for (const auto& k : r.keys()) found = found || k.rfind(stem, 0) == 0;
    EXPECT_TRUE(found) << stem;
  }
  for (const auto& k : r.keys()) {
    bool known = false;
    for (const auto& stem : stems) known = known || k.rfind(stem, 0) == 0;
    EXPECT_TRUE(known) << "unexpected key " << k;
  }
  auto loaded = make(2, true, CriticKeys::Indexed, 77);  // other initial weights, overwritten by load
  loaded.load(r, "agent.x.");
  EXPECT_EQ(loaded.critic(1).net().params(), critics.critic(1).net().params());
  EXPECT_EQ(loaded.target(0).net().params(), critics.target(0).net().params());

  auto single = make(1, false, CriticKeys::Single);
  ArchiveWriter ws;
  single.save(ws, "agent.spac.");
  const auto rs = ArchiveReader::from_bytes(ws.serialize(), "test");
  bool unindexed = false, indexed = false;
  for (const auto& k : rs.keys()) {
    unindexed = unindexed || k.rfind("agent.spac.q.", 0) == 0;
    indexed = indexed || k.rfind("agent.spac.q0", 0) == 0;
  }
  EXPECT_TRUE(unindexed);
  EXPECT_FALSE(indexed);
  EXPECT_THROW(make(2, false, CriticKeys::Single), Error);
}

}  // namespace
}  // namespace rlrepro::algos
