#include "stats/equivalence.hpp"

#include <cmath>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"
#include "stats/welch.hpp"

namespace rlrepro::stats {

TostResult welch_tost(std::span<const double> x, std::span<const double> y, double low, double high) {
  if (!(low < high)) fail("welch_tost: the equivalence region needs low < high, got (", low, ", ", high, ")");
  if (!std::isfinite(low) || !std::isfinite(high)) fail("welch_tost: the equivalence region must be finite");
  // welch_t_test validates the samples and gives d, se and df; its own p is not used.
  const WelchResult w = welch_t_test(x, y, Alternative::two_sided);
  TostResult r;
  r.low = low;
  r.high = high;
  r.mean_difference = w.mean_difference;
  r.standard_error = w.standard_error;
  r.df = w.df;
  r.t_low = (w.mean_difference - low) / w.standard_error;
  r.t_high = (w.mean_difference - high) / w.standard_error;
  const boost::math::students_t dist(w.df);
  using boost::math::cdf;
  using boost::math::complement;
  r.p_above_low = cdf(complement(dist, r.t_low));
  r.p_below_low = cdf(dist, r.t_low);
  r.p_below_high = cdf(dist, r.t_high);
  r.p_above_high = cdf(complement(dist, r.t_high));
  r.p = std::max(r.p_above_low, r.p_below_high);
  return r;
}

DifferenceInterval welch_difference_interval(std::span<const double> x, std::span<const double> y, double confidence) {
  const WelchResult w = welch_t_test(x, y, Alternative::two_sided, confidence);
  return {w.ci_low, w.ci_high};
}

}  // namespace rlrepro::stats
