#pragma once
// Mann–Whitney U test, as scipy.stats.mannwhitneyu (scipy 1.10): U is the statistic of the first
// sample, U_x = R_x - n_x (n_x + 1) / 2 with mid-ranks for ties. The exact p sums the null
// distribution of U (all C(n_x + n_y, n_x) rank assignments equally likely; valid without ties);
// the asymptotic p uses the normal approximation with tie correction of the variance and an
// optional continuity correction. `automatic` picks like scipy: exact when there are no ties and
// at least one sample has at most 8 values, asymptotic otherwise.
#include <cstdint>
#include <span>

#include "stats/alternative.hpp"

namespace rlrepro::stats {

enum class MwuMethod { automatic, exact, asymptotic };

struct MannWhitneyResult {
  double u = 0.0;        // U of the first sample
  double p = 1.0;
  MwuMethod method = MwuMethod::exact;  // the one actually used (never `automatic`)
  bool has_ties = false;
  double z = 0.0;        // the normal deviate (asymptotic method only; 0 for exact)
};

// Fails on empty samples, on non-finite values, and when `exact` is asked for samples with ties.
MannWhitneyResult mann_whitney_u(std::span<const double> x, std::span<const double> y,
                                 Alternative alternative = Alternative::two_sided,
                                 MwuMethod method = MwuMethod::automatic, bool use_continuity = true);

// P(U >= k) under the null for sample sizes m and n (no ties), exact in integer arithmetic as
// long as C(m + n, m) < 2^64.
double mann_whitney_exact_sf(int64_t k, int m, int n);

// rliable's probability of improvement of one task: P(X > Y) + 0.5 P(X = Y) = U_x / (n_x n_y).
double probability_of_improvement(std::span<const double> x, std::span<const double> y);

}  // namespace rlrepro::stats
