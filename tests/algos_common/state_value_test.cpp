// The state-value component shared by SAC v1, SPAC and EAC, in double: the loss against the network's
// own forward pass, its gradient against central finite differences, Vbar against the target
// network, Polyak against its closed form, and the checkpoint keys the three algorithms have always used.
#include "algos/common/state_value.hpp"

#include <gtest/gtest.h>

#include "../support/gradcheck.hpp"

namespace rlrepro::algos {
namespace {

constexpr int kObs = 4, kB = 6;

StateValue<double> make(uint64_t seed) {
  Rng init(seed);
  return StateValue<double>(kObs, {5, 3}, 1e-3, kB, init);
}

TEST(StateValue, LossIsHalfSquaredErrorToTheTargetWithFiniteDifferenceGradient) {
  auto value = make(1);
  const auto t = testing::random_transitions(kObs, 1, kB, 2);
  const Eigen::RowVectorXd target = t.reward;
  const auto loss = [&] { return value.loss_and_grad(t.obs, [&](Eigen::Index i) { return target(i); }); };
  const double l = loss();
  auto ws = value.net().make_workspace(kB);
  const Eigen::RowVectorXd v = value.net().forward(t.obs, ws);
  EXPECT_EQ(value.values().head(kB), v);
  EXPECT_NEAR(l, 0.5 * (v - target).squaredNorm() / kB, 1e-12);
  const Eigen::VectorXd analytic = value.net().grads();
  auto& p = value.net().params();
  testing::expect_gradients_close(analytic, testing::numeric_gradient(p, loss), "value network");
}

TEST(StateValue, BootstrapIsTheTargetNetworkWhichFollowsByPolyak) {
  auto value = make(3);
  const auto t = testing::random_transitions(kObs, 1, kB, 4);
  EXPECT_EQ(value.target().params(), value.net().params());  // Vbar starts as a copy
  value.loss_and_grad(t.obs, [&](Eigen::Index i) { return t.reward(i); });
  value.step();
  EXPECT_NE(value.target().params(), value.net().params());
  const Eigen::VectorXd before = value.target().params();
  value.soft_update_target(0.1);
  const Eigen::VectorXd expected = 0.1 * value.net().params() + 0.9 * before;
  EXPECT_LT((value.target().params() - expected).cwiseAbs().maxCoeff(), 1e-15);
  auto ws = value.target().make_workspace(kB);
  const Eigen::RowVectorXd vbar = value.target().forward(t.next_obs, ws);
  EXPECT_EQ(Eigen::RowVectorXd(value.bootstrap(t.next_obs)), vbar);
}

TEST(StateValue, RoundTripsUnderTheKeysOfEveryValueBasedAlgorithm) {
  auto value = make(5);
  const auto t = testing::random_transitions(kObs, 1, kB, 6);
  value.loss_and_grad(t.obs, [&](Eigen::Index i) { return t.reward(i); });
  value.step();
  ArchiveWriter w;
  value.save(w, "agent.eac.");
  const auto r = ArchiveReader::from_bytes(w.serialize(), "test");
  for (const char* stem : {"agent.eac.v.", "agent.eac.v_target.", "agent.eac.v_opt"}) {
    bool found = false;
    for (const auto& k : r.keys()) found = found || k.rfind(stem, 0) == 0;
    EXPECT_TRUE(found) << stem;
  }
  auto loaded = make(6);
  loaded.load(r, "agent.eac.");
  EXPECT_EQ(loaded.net().params(), value.net().params());
  EXPECT_EQ(loaded.target().params(), value.target().params());
}

}  // namespace
}  // namespace rlrepro::algos
