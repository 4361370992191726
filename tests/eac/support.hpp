#pragma once
// Shared by the EAC tests: the suite's central differences (tests/support/gradcheck.hpp) and tiny
// double-precision batches (with the noise draws eps, eta that EAC's losses take).
#include <cstdint>

#include <Eigen/Core>

#include "algos/eac/eac_core.hpp"
#include "core/rng.hpp"
#include "tests/support/gradcheck.hpp"

namespace rlrepro::algos::eac_testing {

using rlrepro::testing::expect_gradients_close;
using rlrepro::testing::numeric_gradient;

struct TinyBatch {
  Eigen::MatrixXd obs, action, next_obs, eps, eta;
  Eigen::RowVectorXd reward, terminated;
  EacBatch<double> view() const { return {obs, action, next_obs, reward, terminated}; }
};

inline TinyBatch tiny_batch(int obs_dim, int act_dim, int B, uint64_t seed) {
  Rng rng(seed);
  TinyBatch b;
  const auto fill = [&](Eigen::MatrixXd& m, int rows) {
    m.resize(rows, B);
    for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.normal();
  };
  fill(b.obs, obs_dim);
  fill(b.next_obs, obs_dim);
  fill(b.eps, act_dim);
  fill(b.eta, obs_dim);
  b.action.resize(act_dim, B);
  for (Eigen::Index i = 0; i < b.action.size(); ++i) b.action(i) = rng.uniform(-0.9, 0.9);
  b.reward.resize(B);
  b.terminated.resize(B);
  for (int i = 0; i < B; ++i) {
    b.reward(i) = rng.normal();
    b.terminated(i) = i % 3 == 1 ? 1.0 : 0.0;
  }
  return b;
}

inline EacSettings tiny_settings() {
  EacSettings s;
  s.hidden = {5, 4};
  s.model_hidden = {6, 5};
  s.batch_size = 6;
  s.beta = 0.7;
  return s;
}

}  // namespace rlrepro::algos::eac_testing
