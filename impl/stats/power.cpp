#include "stats/power.hpp"

#include <cmath>

#include <algorithm>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>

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

namespace {

struct MarginDesign {
  double sigma_d = 0.0;  // standard error of the difference at the planning stds
  double nu = 0.0;       // Welch–Satterthwaite df
  double t_crit = 0.0;   // t_{1-alpha, nu}
};

MarginDesign margin_design(const char* who, double delta, double std_1, int n_1, double std_2, int n_2, double margin,
                           double alpha) {
  if (n_1 < 2 || n_2 < 2) fail(who, ": each group needs at least 2 seeds (got ", n_1, " and ", n_2, ")");
  if (!(alpha > 0.0 && alpha < 1.0)) fail(who, ": alpha must lie in (0, 1), got ", alpha);
  if (!(std_1 >= 0.0 && std_2 >= 0.0) || !(std_1 > 0.0 || std_2 > 0.0) || !std::isfinite(std_1) || !std::isfinite(std_2))
    fail(who, ": standard deviations must be finite, nonnegative and not both zero (got ", std_1, " and ", std_2, ")");
  if (!(margin > 0.0) || !std::isfinite(margin)) fail(who, ": margin must be positive and finite, got ", margin);
  if (!std::isfinite(delta)) fail(who, ": the true difference must be finite, got ", delta);
  MarginDesign d;
  const double v1 = std_1 * std_1, v2 = std_2 * std_2;
  d.sigma_d = std::sqrt(v1 / n_1 + v2 / n_2);
  d.nu = welch_df(v1, n_1, v2, n_2);
  d.t_crit = boost::math::quantile(boost::math::complement(boost::math::students_t(d.nu), alpha));
  return d;
}

// P(a - c S > Z > b + c S) = Phi(a - c S) - Phi(b + c S), written with whichever tails keep the
// difference free of cancellation.
double normal_band(double upper, double lower) {
  if (!(upper > lower)) return 0.0;
  const boost::math::normal n;
  using boost::math::cdf;
  using boost::math::complement;
  if (lower > 0.0) return cdf(complement(n, lower)) - cdf(complement(n, upper));
  return cdf(n, upper) - cdf(n, lower);
}

}  // namespace

double noninferiority_power(double delta, double std_1, int n_1, double std_2, int n_2, double margin, double alpha) {
  const MarginDesign d = margin_design("noninferiority_power", delta, std_1, n_1, std_2, n_2, margin, alpha);
  const boost::math::non_central_t nct(d.nu, (delta + margin) / d.sigma_d);
  return boost::math::cdf(boost::math::complement(nct, d.t_crit));
}

double tost_power(double delta, double std_1, int n_1, double std_2, int n_2, double margin, double alpha) {
  // At alpha >= 0.5 the two one-sided rejection regions overlap whatever the data (t_c <= 0).
  if (!(alpha < 0.5)) fail("tost_power: alpha must lie in (0, 0.5), got ", alpha);
  const MarginDesign d = margin_design("tost_power", delta, std_1, n_1, std_2, n_2, margin, alpha);
  const double a = (margin - delta) / d.sigma_d, b = (-margin - delta) / d.sigma_d, c = d.t_crit;
  // The band is empty once b + c s >= a - c s.
  const double s_empty = (a - b) / (2.0 * c);
  // S = sqrt(V / nu), V ~ chi^2_nu: its density is 2 nu s f_V(nu s^2). Integrating between far
  // quantiles keeps the quadrature on the density's bulk when nu is large (a narrow peak at 1).
  const boost::math::chi_squared chi2(d.nu);
  constexpr double kTail = 1e-15;
  const double s_lo = std::sqrt(boost::math::quantile(chi2, kTail) / d.nu);
  const double s_hi = std::sqrt(boost::math::quantile(boost::math::complement(chi2, kTail)) / d.nu);
  const double upper = std::min(s_empty, s_hi);
  if (!(upper > s_lo)) return 0.0;
  const auto integrand = [&](double s) {
    return normal_band(a - c * s, b + c * s) * 2.0 * d.nu * s * boost::math::pdf(chi2, d.nu * s * s);
  };
  const double p = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(integrand, s_lo, upper, 15, 1e-12);
  return std::clamp(p, 0.0, 1.0);
}

SeedsNeeded margin_seeds_needed(MarginTest test, double delta, double std_1, double std_2, double margin, double alpha,
                                double target_power, int max_seeds) {
  if (!(target_power > 0.0 && target_power < 1.0))
    fail("margin_seeds_needed: target_power must lie in (0, 1), got ", target_power);
  if (max_seeds < 2) fail("margin_seeds_needed: max_seeds must be at least 2, got ", max_seeds);
  const auto power_at = [&](int n) {
    return test == MarginTest::tost ? tost_power(delta, std_1, n, std_2, n, margin, alpha)
                                    : noninferiority_power(delta, std_1, n, std_2, n, margin, alpha);
  };
  SeedsNeeded r;
  r.seeds = 2;
  r.power = power_at(2);  // also validates the arguments
  const bool hopeless = test == MarginTest::tost ? !(std::fabs(delta) < margin) : !(delta > -margin);
  if (hopeless) return r;
  // A plain scan at small N, where the df moves fast; beyond it the power rises with N (sigma_d
  // shrinks, nu grows), so doubling then bisection finds the first sufficient N.
  constexpr int kScan = 64;
  for (int n = 2; n <= std::min(kScan, max_seeds); ++n) {
    r.seeds = n;
    r.power = power_at(n);
    if (r.power >= target_power) {
      r.reached = true;
      return r;
    }
  }
  int lo = std::min(kScan, max_seeds), hi = lo;  // power(lo) < target
  double p_hi = r.power;
  while (hi < max_seeds) {
    hi = std::min(max_seeds, 2 * hi);
    p_hi = power_at(hi);
    if (p_hi >= target_power) break;
    lo = hi;
  }
  r.seeds = hi;
  r.power = p_hi;
  if (p_hi < target_power) return r;
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    const double p = power_at(mid);
    if (p >= target_power) {
      hi = mid;
      p_hi = p;
    } else {
      lo = mid;
    }
  }
  r.reached = true;
  r.seeds = hi;
  r.power = p_hi;
  return r;
}

}  // namespace rlrepro::stats
