#pragma once
// Bootstrap confidence intervals of a statistic of one sample, as scipy.stats.bootstrap defines them
// (scipy 1.10): resample n values with replacement `resamples` times; "percentile" takes the
// alpha/2 and 1 - alpha/2 quantiles of the bootstrap distribution; "BCa" (Efron 1987) moves those
// levels by the bias correction z0 = Phi^-1(percentile of the estimate in the bootstrap distribution,
// counting ties as half) and the jackknife acceleration a = sum U^3 / (6 (sum U^2)^1.5). Quantiles
// interpolate linearly (numpy.percentile's default).
#include <functional>
#include <span>
#include <vector>

#include "core/rng.hpp"

namespace rlrepro::stats {

enum class BootstrapMethod { percentile, bca };

// A statistic of one sample. It may reorder the values it is given (they are scratch copies).
using Statistic = std::function<double(std::span<double> sample)>;
Statistic mean_statistic();
Statistic median_statistic();
Statistic iqm_statistic();

struct BootstrapOptions {
  int resamples = 9999;  // scipy's default
  double confidence = 0.95;
  BootstrapMethod method = BootstrapMethod::bca;
};

struct BootstrapCI {
  double estimate = 0.0;        // the statistic of the original sample
  double low = 0.0, high = 0.0;
  double level_low = 0.0, level_high = 0.0;  // quantile levels the ends were read at
  double bias_z0 = 0.0;         // BCa only (0 for percentile)
  double acceleration = 0.0;    // BCa only (0 for percentile)
  double standard_error = 0.0;  // standard deviation of the bootstrap distribution (ddof = 1)
  int resamples = 0;
};

// BCa fails when the estimate lies outside every bootstrap replicate (z0 infinite). When every
// jackknife value is the same the acceleration is taken as 0 (scipy would return NaN there).
BootstrapCI bootstrap_ci(std::span<const double> sample, const Statistic& statistic, Rng& rng,
                         const BootstrapOptions& options = {});

// The BCa acceleration alone (deterministic: from the jackknife), exposed for tests.
double jackknife_acceleration(std::span<const double> sample, const Statistic& statistic);

// Percentile-of-score with ties counted half, as scipy's BCa uses: (#{b < s} + #{b <= s}) / (2 B).
double percentile_of_score(std::span<const double> sorted_replicates, double score);

}  // namespace rlrepro::stats
