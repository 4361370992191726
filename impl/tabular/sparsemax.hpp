#pragma once
// Sparsemax (Martins & Astudillo 2016) and its convex conjugate spmax, the policy and value of the
// sparse Tsallis MDP (SPAC paper, eq. 3). Sort z decreasingly; the support is the largest k with
// 1 + k z_(k) > sum_{j<=k} z_(j); tau = (sum_{j<=k} z_(j) - 1) / k; p_i = max(z_i - tau, 0), which
// is exactly 0 outside the support. spmax(z) = 1/2 sum_{i in S} (z_i^2 - tau^2) + 1/2
//                                           = max_{p in simplex} <p, z> + 1/2 (1 - ||p||^2).
#include <span>

namespace rlrepro::tabular {

struct SparsemaxResult {
  double tau = 0.0;
  int support_size = 0;
  double spmax = 0.0;
};

// Writes sparsemax(z) into p (same length as z) and returns the threshold, support size and spmax.
SparsemaxResult sparsemax(std::span<const double> z, std::span<double> p);
double spmax(std::span<const double> z);

}  // namespace rlrepro::tabular
