#pragma once
// Shared by the DQN tests: central finite differences (the independent computation the analytic
// gradients are checked against), tiny double batches, and direct access to Linear layers so that
// tests can set weights by hand.
#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "algos/dqn/dqn_core.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos::testing {

// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h for every coordinate (restored afterwards).
inline Eigen::VectorXd numeric_gradient(Eigen::VectorXd& x, const std::function<double()>& f, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x(i);
    x(i) = saved + h;
    const double up = f();
    x(i) = saved - h;
    const double down = f();
    x(i) = saved;
    g(i) = (up - down) / (2 * h);
  }
  return g;
}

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
