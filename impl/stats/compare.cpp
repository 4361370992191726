#include "stats/compare.hpp"

#include <cmath>

#include "core/error.hpp"
#include "stats/descriptive.hpp"

namespace rlrepro::stats {

OneSidedComparison one_sided_compare(std::span<const double> better, std::span<const double> worse, double alpha,
                                     double target_power) {
  if (!(alpha > 0.0 && alpha < 1.0)) fail("one_sided_compare: alpha must lie in (0, 1), got ", alpha);
  OneSidedComparison c;
  c.alpha = alpha;
  c.welch = welch_t_test(better, worse, Alternative::greater, 1.0 - alpha);
  c.n_better = static_cast<int>(better.size());
  c.n_worse = static_cast<int>(worse.size());
  c.mean_better = mean(better);
  c.mean_worse = mean(worse);
  c.std_better = sample_std(better);
  c.std_worse = sample_std(worse);
  c.mean_difference = c.welch.mean_difference;
  const double pooled_var = ((c.n_better - 1) * c.std_better * c.std_better + (c.n_worse - 1) * c.std_worse * c.std_worse) /
                            (c.n_better + c.n_worse - 2);
  c.cohens_d = c.mean_difference / std::sqrt(pooled_var);
  c.lower_bound = c.welch.ci_low;
  const WelchResult two_sided = welch_t_test(better, worse, Alternative::two_sided, 0.95);
  c.ci95_low = two_sided.ci_low;
  c.ci95_high = two_sided.ci_high;
  c.power = welch_power(c.mean_difference, c.std_better, c.n_better, c.std_worse, c.n_worse, alpha);
  c.seeds_needed = seeds_needed(c.mean_difference, c.std_better, c.std_worse, alpha, target_power);
  return c;
}

}  // namespace rlrepro::stats
