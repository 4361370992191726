#include "stats/welch.hpp"

#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"
#include "stats/descriptive.hpp"

namespace rlrepro::stats {

double welch_df(double var_x, double n_x, double var_y, double n_y) {
  const double a = var_x / n_x, b = var_y / n_y;
  return (a + b) * (a + b) / (a * a / (n_x - 1.0) + b * b / (n_y - 1.0));
}

WelchResult welch_t_test(std::span<const double> x, std::span<const double> y, Alternative alternative,
                         double confidence) {
  if (x.size() < 2 || y.size() < 2)
    fail("welch_t_test: each sample needs at least 2 values (got ", x.size(), " and ", y.size(), ")");
  if (!(confidence > 0.0 && confidence < 1.0)) fail("welch_t_test: confidence must lie in (0, 1), got ", confidence);
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  const double vx = sample_variance(x), vy = sample_variance(y);
  WelchResult r;
  r.alternative = alternative;
  r.confidence = confidence;
  r.mean_difference = mean(x) - mean(y);
  r.standard_error = std::sqrt(vx / nx + vy / ny);
  if (!(r.standard_error > 0.0))
    fail("welch_t_test: both samples have zero variance (every value equal), so the t statistic is undefined");
  if (!std::isfinite(r.standard_error) || !std::isfinite(r.mean_difference))
    fail("welch_t_test: the samples contain a non-finite value");
  r.t = r.mean_difference / r.standard_error;
  r.df = welch_df(vx, nx, vy, ny);

  const boost::math::students_t dist(r.df);
  const double inf = std::numeric_limits<double>::infinity();
  switch (alternative) {
    case Alternative::two_sided: {
      r.p = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(r.t))));
      const double q = boost::math::quantile(boost::math::complement(dist, (1.0 - confidence) / 2.0));
      r.ci_low = r.mean_difference - q * r.standard_error;
      r.ci_high = r.mean_difference + q * r.standard_error;
      break;
    }
    case Alternative::greater: {
      r.p = boost::math::cdf(boost::math::complement(dist, r.t));
      const double q = boost::math::quantile(boost::math::complement(dist, 1.0 - confidence));
      r.ci_low = r.mean_difference - q * r.standard_error;
      r.ci_high = inf;
      break;
    }
    case Alternative::less: {
      r.p = boost::math::cdf(dist, r.t);
      const double q = boost::math::quantile(boost::math::complement(dist, 1.0 - confidence));
      r.ci_low = -inf;
      r.ci_high = r.mean_difference + q * r.standard_error;
      break;
    }
  }
  return r;
}

}  // namespace rlrepro::stats
