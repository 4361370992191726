#include "tabular/operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "tabular/blahut_arimoto.hpp"
#include "tabular/generators.hpp"
#include "tabular/sparsemax.hpp"

namespace rlrepro::tabular {
namespace {

TEST(Sparsemax, HandWorkedValues) {
  // z = (1, 0.5, -1): k = 2 (1 + 2*0.5 = 2 > 1.5; 1 + 3*(-1) = -2 < 0.5), tau = (1.5 - 1)/2 = 0.25,
  // p = (0.75, 0.25, 0), spmax = 1/2 (1 - 0.0625 + 0.25 - 0.0625) + 1/2 = 1.0625.
  std::vector<double> z{1, 0.5, -1}, p(3);
  const auto r = sparsemax(z, p);
  EXPECT_EQ(r.support_size, 2);
  EXPECT_DOUBLE_EQ(r.tau, 0.25);
  EXPECT_DOUBLE_EQ(p[0], 0.75);
  EXPECT_DOUBLE_EQ(p[1], 0.25);
  EXPECT_EQ(p[2], 0.0);
  EXPECT_DOUBLE_EQ(r.spmax, 1.0625);
  // Equal entries: uniform, spmax = z + (1 - 1/n)/2.
  std::vector<double> e{2, 2, 2, 2}, q(4);
  EXPECT_DOUBLE_EQ(sparsemax(e, q).spmax, 2 + 0.5 * (1 - 0.25));
  EXPECT_DOUBLE_EQ(q[3], 0.25);
}

// The policy of each smooth operator is the gradient of its value: d(alpha lse(Q/alpha))/dQ = softmax,
// d(alpha spmax(Q/alpha))/dQ = sparsemax. Central differences in double.
TEST(Operators, PolicyIsTheFiniteDifferenceGradientOfTheValue) {
  Mdp m(1, 4, 0.0);
  for (int a = 0; a < 4; ++a) m.P(0, a, 0) = 1.0;
  const double rewards[4] = {0.3, -0.2, 0.25, 1.1};
  for (Operator op : {Operator::Soft, Operator::Sparse}) {
    const OperatorParams params{op, 0.7};
    for (int a = 0; a < 4; ++a) m.R(0, a) = rewards[a];
    const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(1);
    const Eigen::MatrixXd pi = apply_operator(m, v0, params).pi;
    for (int a = 0; a < 4; ++a) {
      constexpr double h = 1e-6;
      m.R(0, a) = rewards[a] + h;
      const double up = apply_operator(m, v0, params).V[0];
      m.R(0, a) = rewards[a] - h;
      const double down = apply_operator(m, v0, params).V[0];
      m.R(0, a) = rewards[a];
      EXPECT_NEAR((up - down) / (2 * h), pi(0, a), 1e-8) << operator_name(op) << " action " << a;
    }
  }
}

TEST(Operators, HardValueIterationMatchesClosedFormOnChain) {
  // Chain of 4, reward 1 on entering state 3: from s, it takes 3 - s steps to first enter (none from
  // 3: staying there pays 1 each step). V(3) = 1/(1-g); V(s) = g^(3-s-1) / (1-g) for s < 3.
  const double g = 0.9;
  const Solution s = value_iteration(make_chain(4, g), {Operator::Hard}, 1e-12);
  EXPECT_NEAR(s.V[3], 1 / (1 - g), 1e-10);
  EXPECT_NEAR(s.V[2], 1 / (1 - g), 1e-10);
  EXPECT_NEAR(s.V[1], g / (1 - g), 1e-10);
  EXPECT_NEAR(s.V[0], g * g / (1 - g), 1e-10);
  EXPECT_EQ(s.pi(0, 2), 1.0);
  const Solution p = policy_iteration(make_chain(4, g), {Operator::Hard}, 1e-12);
  EXPECT_LT(sup_distance(s.V, p.V), 2e-12);
}

TEST(Operators, PolicyEvaluationMatchesRegularisedReturnSeries) {
  // V^pi = sum_t gamma^t P_pi^t r_pi, summed term by term.
  const Mdp m = make_garnet(5, 3, 2, 4, 0.7);
  Eigen::MatrixXd pi(5, 3);
  Rng rng(3);
  for (int s = 0; s < 5; ++s) {
    double sum = 0;
    for (int a = 0; a < 3; ++a) sum += pi(s, a) = rng.uniform(0.1, 1);
    pi.row(s) /= sum;
  }
  for (Operator op : {Operator::Hard, Operator::Soft, Operator::Sparse, Operator::Empowered}) {
    const OperatorParams params{op, 0.4, 0.3};
    const Eigen::VectorXd r = regularised_reward(m, pi, params);
    Eigen::MatrixXd p_pi = Eigen::MatrixXd::Zero(5, 5);
    for (int s = 0; s < 5; ++s)
      for (int a = 0; a < 3; ++a)
        for (int n = 0; n < 5; ++n) p_pi(s, n) += pi(s, a) * m.P(s, a, n);
    Eigen::VectorXd series = Eigen::VectorXd::Zero(5), term = r;
    for (int t = 0; t < 200; ++t) {
      series += term;
      term = m.gamma * (p_pi * term);
    }
    EXPECT_LT(sup_distance(policy_evaluation(m, pi, params), series), 1e-12) << operator_name(op);
  }
}

TEST(Operators, RejectsBadParameters) {
  const Mdp m = make_chain(3);
  EXPECT_THROW(apply_operator(m, Eigen::VectorXd::Zero(3), {Operator::Soft, 0.0}), Error);
  EXPECT_THROW(apply_operator(m, Eigen::VectorXd::Zero(3), {Operator::Empowered, 1.0, -1.0}), Error);
  EXPECT_THROW(apply_operator(m, Eigen::VectorXd::Zero(2), {Operator::Hard}), Error);
  EXPECT_THROW(parse_operator("greedy"), Error);
  EXPECT_EQ(parse_operator("empowered"), Operator::Empowered);
}

TEST(BlahutArimoto, BoundsBracketTheKnownCapacity) {
  // Z-channel with crossover 0.5: capacity log2(5/4) bits (closed form for p = 1/2).
  Eigen::MatrixXd z(2, 2);
  z << 1, 0, 0.5, 0.5;
  const auto c = channel_capacity_bits(z, 1e-12);
  EXPECT_NEAR(c.bits, std::log2(1.25), 1e-11);
  EXPECT_LE(c.bits, std::log2(1.25) + 1e-15);  // the lower bound never exceeds the capacity
  EXPECT_LT(c.gap_bits, 1e-12);
  // A noiseless channel with 3 distinct outputs converges to log2 3.
  EXPECT_NEAR(channel_capacity_bits(Eigen::MatrixXd::Identity(3, 3), 1e-12).bits, std::log2(3.0), 1e-11);
  EXPECT_THROW(blahut_arimoto(z, Eigen::VectorXd(), 1e-300, 3), Error);  // cannot reach it in 3 steps
}

}  // namespace
}  // namespace rlrepro::tabular
