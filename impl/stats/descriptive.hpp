#pragma once
// Summary statistics of one sample of per-seed numbers. Definitions follow numpy/scipy so that
// results can be checked against them: sample variance with n-1, median as numpy.median, the
// quantile as numpy.percentile's default (linear interpolation between order statistics), and the
// trimmed mean as scipy.stats.trim_mean (cut floor(proportion * n) values from each end).
#include <span>

namespace rlrepro::stats {

double mean(std::span<const double> sample);
double sample_variance(std::span<const double> sample);  // divides by n - 1; needs n >= 2
double sample_std(std::span<const double> sample);
double median(std::span<const double> sample);
double trimmed_mean(std::span<const double> sample, double proportion_to_cut);
// Interquartile mean (rliable): the 25% trimmed mean, i.e. the mean of the middle half.
double iqm(std::span<const double> sample);
// q in [0, 1]; `sorted` must be sorted ascending.
double quantile_sorted(std::span<const double> sorted, double q);

// In-place variants: they reorder `sample` instead of copying it (used inside bootstrap loops).
double median_inplace(std::span<double> sample);
double trimmed_mean_inplace(std::span<double> sample, double proportion_to_cut);

}  // namespace rlrepro::stats
