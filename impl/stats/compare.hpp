#pragma once
// What the verdict engine needs per "A beats B" claim, in one call: the one-sided Welch test of
// better > worse, effect sizes, intervals, the power at the observed effect and the seeds needed.
#include <span>

#include "stats/power.hpp"
#include "stats/welch.hpp"

namespace rlrepro::stats {

struct OneSidedComparison {
  int n_better = 0, n_worse = 0;
  double mean_better = 0.0, mean_worse = 0.0;
  double std_better = 0.0, std_worse = 0.0;  // sample standard deviations (n - 1)
  double alpha = 0.05;
  WelchResult welch;                // alternative "greater": better's mean exceeds worse's
  double mean_difference = 0.0;     // mean_better - mean_worse
  double cohens_d = 0.0;            // mean_difference / pooled standard deviation
  double lower_bound = 0.0;         // one-sided (1 - alpha) lower bound of the difference (> 0 iff p < alpha)
  double ci95_low = 0.0, ci95_high = 0.0;  // two-sided 95% Welch interval of the difference
  double power = 0.0;               // at the observed difference and stds, with these sample sizes
  SeedsNeeded seeds_needed;         // seeds per algorithm for 0.8 power at the observed difference and stds
};

OneSidedComparison one_sided_compare(std::span<const double> better, std::span<const double> worse,
                                     double alpha = 0.05, double target_power = 0.8);

}  // namespace rlrepro::stats
