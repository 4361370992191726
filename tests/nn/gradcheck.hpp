#pragma once
// Central finite differences in double: the independent computation every analytic gradient of
// the nn module is checked against.
#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace rlrepro::nn::testing {

inline Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.normal(0.0, scale);
  return m;
}

// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h, for every coordinate of x (modified and restored).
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
// functions both are below 1e-8, so 1e-6 relative to the gradient's scale has a wide margin and
// still catches any real mistake (which is O(1)).
inline void expect_gradients_close(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric, const char* what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what;
  if (numeric.size() == 0) return;  // e.g. the parameters of an activation-only network
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < analytic.size(); ++i)
    ASSERT_NEAR(analytic(i), numeric(i), 1e-6 * scale) << what << " coordinate " << i;
}

}  // namespace rlrepro::nn::testing
