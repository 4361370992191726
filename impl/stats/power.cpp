#include "stats/power.hpp"

#include <cmath>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"
#include "stats/welch.hpp"

namespace rlrepro::stats {

double welch_power(double effect, double std_1, int n_1, double std_2, int n_2, double alpha) {
  if (n_1 < 2 || n_2 < 2) fail("welch_power: each algorithm needs at least 2 seeds (got ", n_1, " and ", n_2, ")");
  if (!(alpha > 0.0 && alpha < 1.0)) fail("welch_power: alpha must lie in (0, 1), got ", alpha);
  if (!(std_1 >= 0.0 && std_2 >= 0.0) || !(std_1 > 0.0 || std_2 > 0.0))
    fail("welch_power: standard deviations must be nonnegative and not both zero (got ", std_1, " and ", std_2, ")");
  if (!std::isfinite(effect)) fail("welch_power: effect must be finite, got ", effect);
  const double v1 = std_1 * std_1, v2 = std_2 * std_2;
  const double nu = welch_df(v1, n_1, v2, n_2);
  const double t_eps = effect / std::sqrt(v1 / n_1 + v2 / n_2);
  const boost::math::students_t dist(nu);
  const double t_crit = boost::math::quantile(boost::math::complement(dist, alpha));
  return boost::math::cdf(boost::math::complement(dist, t_crit - t_eps));  // 1 - beta
}

double welch_power(double effect, double std_1, double std_2, int seeds, double alpha) {
  return welch_power(effect, std_1, seeds, std_2, seeds, alpha);
}

SeedsNeeded seeds_needed(double effect, double std_1, double std_2, double alpha, double target_power,
                         int max_seeds) {
  if (!(target_power > 0.0 && target_power < 1.0))
    fail("seeds_needed: target_power must lie in (0, 1), got ", target_power);
  if (max_seeds < 2) fail("seeds_needed: max_seeds must be at least 2, got ", max_seeds);
  SeedsNeeded r;
  // Power need not be monotone in N at tiny N (nu and t_eps both move), so scan upward.
  for (int n = 2; n <= max_seeds; ++n) {
    r.power = welch_power(effect, std_1, std_2, n, alpha);
    r.seeds = n;
    if (r.power >= target_power) {
      r.reached = true;
      return r;
    }
    if (effect <= 0.0) break;  // the power never exceeds alpha then; no N helps
  }
  return r;
}

}  // namespace rlrepro::stats
