#include "stats/bootstrap.hpp"

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/normal.hpp>

#include "core/error.hpp"
#include "stats/descriptive.hpp"

namespace rlrepro::stats {

Statistic mean_statistic() {
  return [](std::span<double> s) { return mean(std::span<const double>(s)); };
}
Statistic median_statistic() {
  return [](std::span<double> s) { return median_inplace(s); };
}
Statistic iqm_statistic() {
  return [](std::span<double> s) { return trimmed_mean_inplace(s, 0.25); };
}

double percentile_of_score(std::span<const double> sorted_replicates, double score) {
  const auto below = std::lower_bound(sorted_replicates.begin(), sorted_replicates.end(), score);
  const auto at_or_below = std::upper_bound(sorted_replicates.begin(), sorted_replicates.end(), score);
  const double n_less = static_cast<double>(below - sorted_replicates.begin());
  const double n_leq = static_cast<double>(at_or_below - sorted_replicates.begin());
  return (n_less + n_leq) / (2.0 * static_cast<double>(sorted_replicates.size()));
}

double jackknife_acceleration(std::span<const double> sample, const Statistic& statistic) {
  const size_t n = sample.size();
  if (n < 2) fail("jackknife_acceleration: needs at least 2 values, got ", n);
  std::vector<double> theta(n), scratch(n - 1);
  for (size_t i = 0; i < n; ++i) {
    size_t k = 0;
    for (size_t j = 0; j < n; ++j)
      if (j != i) scratch[k++] = sample[j];
    theta[i] = statistic(scratch);
  }
  const double theta_dot = mean(theta);
  double num = 0.0, den = 0.0;
  for (double t : theta) {
    // (n - 1) scales numerator and denominator alike; kept so the terms read as in scipy.
    const double u = static_cast<double>(n - 1) * (theta_dot - t);
    num += u * u * u;
    den += u * u;
  }
  if (!(den > 0.0)) return 0.0;
  return num / (6.0 * std::pow(den, 1.5));
}

BootstrapCI bootstrap_ci(std::span<const double> sample, const Statistic& statistic, Rng& rng,
                         const BootstrapOptions& options) {
  const size_t n = sample.size();
  if (n < 2) fail("bootstrap_ci: the sample needs at least 2 values, got ", n);
  if (options.resamples < 2) fail("bootstrap_ci: resamples must be at least 2, got ", options.resamples);
  if (!(options.confidence > 0.0 && options.confidence < 1.0))
    fail("bootstrap_ci: confidence must lie in (0, 1), got ", options.confidence);
  for (double v : sample)
    if (!std::isfinite(v)) fail("bootstrap_ci: the sample contains a non-finite value");

  BootstrapCI ci;
  ci.resamples = options.resamples;
  std::vector<double> scratch(sample.begin(), sample.end());
  ci.estimate = statistic(scratch);

  std::vector<double> replicates(static_cast<size_t>(options.resamples));
  for (double& r : replicates) {
    for (double& v : scratch) v = sample[rng.uniform_int(n)];
    r = statistic(scratch);
  }
  ci.standard_error = sample_std(replicates);
  std::sort(replicates.begin(), replicates.end());

  const double alpha = (1.0 - options.confidence) / 2.0;
  ci.level_low = alpha;
  ci.level_high = 1.0 - alpha;
  if (options.method == BootstrapMethod::bca) {
    const double p0 = percentile_of_score(replicates, ci.estimate);
    if (!(p0 > 0.0 && p0 < 1.0))
      fail("bootstrap_ci: BCa is undefined here: the estimate lies outside every bootstrap replicate "
           "(bias correction infinite); use the percentile method");
    const boost::math::normal standard;
    ci.bias_z0 = boost::math::quantile(standard, p0);
    ci.acceleration = jackknife_acceleration(sample, statistic);
    const auto adjusted = [&](double z) {
      const double shifted = ci.bias_z0 + z;
      return boost::math::cdf(standard, ci.bias_z0 + shifted / (1.0 - ci.acceleration * shifted));
    };
    const double z_alpha = boost::math::quantile(standard, alpha);
    ci.level_low = adjusted(z_alpha);
    ci.level_high = adjusted(-z_alpha);
  }
  ci.low = quantile_sorted(replicates, ci.level_low);
  ci.high = quantile_sorted(replicates, ci.level_high);
  return ci;
}

}  // namespace rlrepro::stats
