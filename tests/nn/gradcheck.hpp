#pragma once
// The nn tests' gradient-check helpers: the suite's central differences (tests/support/gradcheck.hpp)
// and random inputs.
#include <Eigen/Core>

#include "core/rng.hpp"
#include "tests/support/gradcheck.hpp"

namespace rlrepro::nn::testing {

using rlrepro::testing::expect_gradients_close;
using rlrepro::testing::numeric_gradient;

inline Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.normal(0.0, scale);
  return m;
}

}  // namespace rlrepro::nn::testing
