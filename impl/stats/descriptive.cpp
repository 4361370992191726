#include "stats/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.hpp"

namespace rlrepro::stats {

namespace {
void require_nonempty(std::span<const double> sample, const char* what) {
  if (sample.empty()) fail(what, ": the sample is empty");
}
}  // namespace

double mean(std::span<const double> sample) {
  require_nonempty(sample, "mean");
  return std::accumulate(sample.begin(), sample.end(), 0.0) / static_cast<double>(sample.size());
}

double sample_variance(std::span<const double> sample) {
  if (sample.size() < 2) fail("sample_variance: needs at least 2 values, got ", sample.size());
  const double m = mean(sample);
  double ss = 0.0;
  for (double v : sample) ss += (v - m) * (v - m);
  return ss / static_cast<double>(sample.size() - 1);
}

double sample_std(std::span<const double> sample) { return std::sqrt(sample_variance(sample)); }

double median_inplace(std::span<double> sample) {
  require_nonempty(std::span<const double>(sample), "median");
  const size_t n = sample.size();
  const auto mid = sample.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(sample.begin(), mid, sample.end());
  if (n % 2 == 1) return *mid;
  const double below = *std::max_element(sample.begin(), mid);
  return 0.5 * (below + *mid);
}

double median(std::span<const double> sample) {
  std::vector<double> copy(sample.begin(), sample.end());
  return median_inplace(copy);
}

double trimmed_mean_inplace(std::span<double> sample, double proportion_to_cut) {
  require_nonempty(std::span<const double>(sample), "trimmed_mean");
  if (!(proportion_to_cut >= 0.0 && proportion_to_cut < 0.5))
    fail("trimmed_mean: proportion_to_cut must lie in [0, 0.5), got ", proportion_to_cut);
  const size_t n = sample.size();
  // scipy.stats.trim_mean: lowercut = int(proportiontocut * nobs), keep sorted[lowercut : n - lowercut].
  const size_t cut = static_cast<size_t>(proportion_to_cut * static_cast<double>(n));
  std::sort(sample.begin(), sample.end());
  double sum = 0.0;
  for (size_t i = cut; i < n - cut; ++i) sum += sample[i];
  return sum / static_cast<double>(n - 2 * cut);
}

double trimmed_mean(std::span<const double> sample, double proportion_to_cut) {
  std::vector<double> copy(sample.begin(), sample.end());
  return trimmed_mean_inplace(copy, proportion_to_cut);
}

double iqm(std::span<const double> sample) { return trimmed_mean(sample, 0.25); }

double quantile_sorted(std::span<const double> sorted, double q) {
  require_nonempty(sorted, "quantile");
  if (!(q >= 0.0 && q <= 1.0)) fail("quantile: level must lie in [0, 1], got ", q);
  // numpy.percentile's default "linear" method: virtual index q * (n - 1).
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

}  // namespace rlrepro::stats
