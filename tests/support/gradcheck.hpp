#pragma once
// Central finite differences in double: the independent computation every analytic gradient in the
// suite's tests is checked against, and the tiny random transition batch the algorithms' loss
// gradients are checked on.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace rlrepro::testing {

// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h for every coordinate of x, a parameter vector
// or any Eigen matrix (entries in storage order). x is modified in place and restored exactly.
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

// Central differences have O(h^2) truncation and O(eps/h) rounding error: with h = 1e-6 on O(1)
// smooth functions both are below 1e-8, so 1e-6 relative to the gradient's scale has a wide margin
// and still catches any real mistake (which is O(1)). A ReLU kink crossed by +-h would also show as
// an O(1) error, which the tiny random nets of these tests make vanishingly unlikely.
// Stops at the first coordinate out of tolerance (a wrong gradient is usually wrong in many).
inline void expect_gradients_close(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric, const char* what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what << ": analytic and numeric gradients differ in length";
  if (numeric.size() == 0) return;  // e.g. the parameters of an activation-only network
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  const double tolerance = 1e-6 * scale;
  for (Eigen::Index i = 0; i < analytic.size(); ++i)
    ASSERT_NEAR(analytic(i), numeric(i), tolerance)
        << std::setprecision(std::numeric_limits<double>::max_digits10) << what << ": coordinate " << i << " of "
        << analytic.size() << ": analytic " << analytic(i) << ", numeric " << numeric(i) << ", tolerance "
        << tolerance;
}

// Continuous-action transitions of a tiny batch (features x batch): standard normal observations,
// actions uniform in (-0.9, 0.9) so that tanh-squashed policies stay away from their saturation,
// standard normal rewards and every third transition (from the second) terminal. The draws come in
// a fixed order from one seed, so a test's batch is the same however its helpers wrap it.
struct RandomTransitions {
  Eigen::MatrixXd obs, action, next_obs;
  Eigen::RowVectorXd reward, terminated;
};

inline RandomTransitions random_transitions(int obs_dim, int act_dim, int batch, uint64_t seed) {
  Rng rng(seed);
  RandomTransitions t;
  t.obs.resize(obs_dim, batch);
  t.next_obs.resize(obs_dim, batch);
  t.action.resize(act_dim, batch);
  t.reward.resize(batch);
  t.terminated.resize(batch);
  for (Eigen::Index i = 0; i < t.obs.size(); ++i) t.obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < t.next_obs.size(); ++i) t.next_obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < t.action.size(); ++i) t.action(i) = rng.uniform(-0.9, 0.9);
  for (int i = 0; i < batch; ++i) {
    t.reward(i) = rng.normal();
    t.terminated(i) = i % 3 == 1 ? 1.0 : 0.0;
  }
  return t;
}

}  // namespace rlrepro::testing
