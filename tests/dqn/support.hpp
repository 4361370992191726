#pragma once
// Shared by the DQN tests: the suite's central differences (tests/support/gradcheck.hpp), tiny
// double batches, and direct access to Linear layers so that tests can set weights by hand.
#include <cstdint>
#include <variant>

#include <Eigen/Core>

#include "algos/dqn/dqn_core.hpp"
#include "core/rng.hpp"
#include "tests/support/gradcheck.hpp"

namespace rlrepro::algos::testing {

using rlrepro::testing::expect_gradients_close;
using rlrepro::testing::numeric_gradient;

inline nn::Linear<double>& linear_layer(QNetwork<double>& q, size_t index) {
  return std::get<nn::Linear<double>>(q.net().layer(index));
}

struct TinyBatch {
  Eigen::MatrixXd obs, action, next_obs;
  Eigen::RowVectorXd reward, terminated;
  DqnBatch<double> view() const { return {obs, action, next_obs, reward, terminated}; }
};

inline TinyBatch random_batch(int obs_dim, int n_actions, int B, uint64_t seed) {
  Rng rng(seed);
  TinyBatch b;
  b.obs.resize(obs_dim, B);
  b.next_obs.resize(obs_dim, B);
  b.action.resize(1, B);
  b.reward.resize(B);
  b.terminated.resize(B);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < b.next_obs.size(); ++i) b.next_obs(i) = rng.normal();
  for (int j = 0; j < B; ++j) {
    b.action(0, j) = static_cast<double>(rng.uniform_int(static_cast<uint64_t>(n_actions)));
    b.reward(j) = 2.0 * rng.normal();  // large enough that some errors fall on the linear part of smooth L1
    b.terminated(j) = j % 3 == 1 ? 1.0 : 0.0;
  }
  return b;
}

}  // namespace rlrepro::algos::testing
