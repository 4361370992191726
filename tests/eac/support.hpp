#pragma once
// Shared by the EAC tests: central finite differences (the independent computation every analytic
// gradient is checked against) and tiny double-precision batches.
#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "algos/eac/eac_core.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos::eac_testing {

// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h for every coordinate (restored afterwards).
template <typename Derived>
Eigen::VectorXd numeric_gradient(Eigen::MatrixBase<Derived>& x, const std::function<double()>& f, double h = 1e-6) {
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

// Central differences on O(1) smooth functions with h = 1e-6 err by < 1e-8; a ReLU kink crossed
// by +-h would show as an O(1) error, which tiny random nets make vanishingly unlikely.
inline void expect_gradients_close(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric, const char* what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what;
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < analytic.size(); ++i)
    ASSERT_NEAR(analytic(i), numeric(i), 1e-6 * scale) << what << " coordinate " << i;
}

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
