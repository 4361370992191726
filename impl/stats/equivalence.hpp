#pragma once
// Equivalence of two groups by TOST, two one-sided Welch tests (Schuirmann 1987; Lakens 2017): with
// the equivalence region (low, high) of the mean difference d = mean(x) - mean(y), the two null
// hypotheses d <= low and d >= high are each tested one-sided with Welch's t (the same statistic,
// standard error and Welch–Satterthwaite df as welch_t_test); equivalence is shown at level alpha
// when both are rejected, so the TOST p-value is the larger of the two. The same construction read
// the other way tests non-equivalence: d < low or d > high.
//
// Equivalently, equivalence at alpha holds exactly when the two-sided (1 - 2 alpha) Welch interval
// of d lies inside (low, high); `interval` returns that interval so reports can show it.
#include <span>

namespace rlrepro::stats {

struct TostResult {
  double low = 0.0, high = 0.0;  // the equivalence region of mean(x) - mean(y)
  double mean_difference = 0.0;
  double standard_error = 0.0;
  double df = 0.0;
  double t_low = 0.0;   // (d - low) / se
  double t_high = 0.0;  // (d - high) / se
  double p_above_low = 1.0;   // H0: d <= low, alternative d > low
  double p_below_high = 1.0;  // H0: d >= high, alternative d < high
  double p = 1.0;             // TOST: max(p_above_low, p_below_high)
  double p_below_low = 1.0;   // H0: d >= low, alternative d < low (the difference lies under the region)
  double p_above_high = 1.0;  // H0: d <= high, alternative d > high (the difference lies over the region)
};

// Needs n >= 2 in each sample, low < high and a nonzero standard error (fails saying which).
TostResult welch_tost(std::span<const double> x, std::span<const double> y, double low, double high);

struct DifferenceInterval {
  double low = 0.0, high = 0.0;
};
// The two-sided Welch interval of mean(x) - mean(y) at the given confidence (0.9 for TOST at 0.05).
DifferenceInterval welch_difference_interval(std::span<const double> x, std::span<const double> y, double confidence);

}  // namespace rlrepro::stats
