#pragma once
// Welch's unequal-variance t-test (Colas et al. 2018's recommended test for comparing RL
// algorithms over seeds), as scipy.stats.ttest_ind(x, y, equal_var=False, alternative=...).
#include <span>

#include "stats/alternative.hpp"

namespace rlrepro::stats {

struct WelchResult {
  Alternative alternative = Alternative::two_sided;
  double t = 0.0;                // (mean(x) - mean(y)) / standard_error
  double df = 0.0;               // Welch–Satterthwaite degrees of freedom
  double p = 1.0;
  double mean_difference = 0.0;  // mean(x) - mean(y)
  double standard_error = 0.0;   // sqrt(var(x)/n_x + var(y)/n_y)
  // Confidence interval of the mean difference that matches the alternative (as scipy >= 1.11
  // reports it): two-sided -> both ends finite; greater -> (low, +inf); less -> (-inf, high).
  double confidence = 0.95;
  double ci_low = 0.0;
  double ci_high = 0.0;
};

// Needs n >= 2 in each sample and a nonzero pooled standard error (when every value of both
// samples is identical the t statistic is undefined, and this fails saying so).
WelchResult welch_t_test(std::span<const double> x, std::span<const double> y,
                         Alternative alternative = Alternative::two_sided, double confidence = 0.95);

// Welch–Satterthwaite degrees of freedom from the two variances and sizes.
double welch_df(double var_x, double n_x, double var_y, double n_y);

}  // namespace rlrepro::stats
