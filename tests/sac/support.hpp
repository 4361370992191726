#pragma once
// Shared by the SAC tests: central finite differences (the independent computation every analytic
// gradient is checked against) and tiny double-precision batches.
#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "algos/sac/sac_core.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos::testing {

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
// by +-h would show as an O(1) error, which the tiny random nets here make vanishingly unlikely.
inline void expect_gradients_close(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric, const char* what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what;
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < analytic.size(); ++i)
    ASSERT_NEAR(analytic(i), numeric(i), 1e-6 * scale) << what << " coordinate " << i;
}

struct TinyBatch {
  Eigen::MatrixXd obs, action, next_obs;
  Eigen::RowVectorXd reward, terminated, weight;
  SacBatch<double> view() const { return {obs, action, next_obs, reward, terminated, weight}; }
};

inline TinyBatch tiny_batch(int obs_dim, int act_dim, int B, uint64_t seed) {
  Rng rng(seed);
  TinyBatch b;
  b.obs.resize(obs_dim, B);
  b.next_obs.resize(obs_dim, B);
  b.action.resize(act_dim, B);
  b.reward.resize(B);
  b.terminated.resize(B);
  b.weight = Eigen::RowVectorXd::Ones(B);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < b.next_obs.size(); ++i) b.next_obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < b.action.size(); ++i) b.action(i) = rng.uniform(-0.9, 0.9);
  for (int i = 0; i < B; ++i) {
    b.reward(i) = rng.normal();
    b.terminated(i) = i % 3 == 1 ? 1.0 : 0.0;
  }
  return b;
}

inline SacSettings tiny_settings(const std::string& variant = "v2") {
  SacSettings s;
  s.variant = variant;
  s.hidden = {5, 4};
  s.batch_size = 6;
  return s;
}

}  // namespace rlrepro::algos::testing
