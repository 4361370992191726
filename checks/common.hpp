#pragma once
// Small helpers shared by the checks.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro::checks {

// A number for a part's name (6 significant digits; cat() prints 17 for exact values).
inline std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

inline double min_of(const Eigen::VectorXd& v) {
  double m = INFINITY;
  for (Eigen::Index i = 0; i < v.size(); ++i) m = std::min(m, v[i]);
  return m;
}
inline double max_of(const Eigen::VectorXd& v) {
  double m = -INFINITY;
  for (Eigen::Index i = 0; i < v.size(); ++i) m = std::max(m, v[i]);
  return m;
}
inline Eigen::VectorXd random_vector(Rng& rng, Eigen::Index n, double lo, double hi) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = rng.uniform(lo, hi);
  return v;
}

}  // namespace rlrepro::checks
