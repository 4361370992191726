#include "stats/bootstrap.hpp"
#include "stats/descriptive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/normal.hpp>

#include "core/error.hpp"
#include "scipy_runner.hpp"
#include "test_samples.hpp"

namespace rlrepro::stats {
namespace {

using testing::close_rel;

TEST(Descriptive, MatchesNumpyAndScipyTrimMean) {
  Rng rng(4);
  nlohmann::json request;
  std::vector<std::vector<double>> samples;
  const std::vector<double> levels{0.0, 0.01, 0.025, 0.3, 0.5, 0.77, 0.975, 1.0};
  for (int n = 1; n <= 40; ++n) {
    samples.push_back(testing::draw_sample(rng, n, n % 3 == 0));
    request["descriptive"].push_back({{"x", samples.back()}, {"levels", levels}});
  }
  RLREPRO_SCIPY_OR_SKIP(ref, request);
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& x = samples[k];
    const auto& r = ref["descriptive"][k];
    SCOPED_TRACE(request["descriptive"][k].dump());
    // Sums in a different order: a few ulps of the largest magnitude.
    double scale = 0.0;
    for (double v : x) scale = std::max(scale, std::abs(v));
    EXPECT_NEAR(mean(x), r["mean"].get<double>(), 1e-13 * scale);
    EXPECT_EQ(median(x), r["median"].get<double>());
    EXPECT_NEAR(iqm(x), r["iqm"].get<double>(), 1e-13 * scale);
    EXPECT_NEAR(trimmed_mean(x, 0.1), r["trim_0.1"].get<double>(), 1e-13 * scale);
    if (x.size() > 1) {
      EXPECT_NEAR(sample_std(x), r["std"].get<double>(), 1e-12 * scale);
    }
    std::vector<double> sorted(x);
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < levels.size(); ++i)
      EXPECT_NEAR(quantile_sorted(sorted, levels[i]), r["quantiles"][i].get<double>(), 1e-13 * scale);
  }
}

// Tolerances for comparing two independent bootstraps of B resamples each (ours and scipy's), at
// z = 5 standard errors:
// - an empirical quantile at level l has level error ~ sqrt(l (1 - l) / B) (binomial count of the
//   replicates below it), so our end read at level l must lie between scipy's replicates' quantiles at
//   l -/+ (2 z sqrt(l (1 - l) / B) + 2 / B) (both sides' errors, plus two steps of interpolation);
// - BCa's percentile of the estimate p0 is an average of two binomial proportions, SD <= 0.5 / sqrt(B)
//   on each side, so |p0 ours - p0 scipy| <= z sqrt(2) 0.5 / sqrt(B); its effect on the levels is
//   carried through the BCa level formula (monotone in p0) into the band;
// - the jackknife acceleration is deterministic: 1e-9 relative.
constexpr int kResamples = 20000;
constexpr double kZ = 5.0;

double level_error(double level) {
  return 2.0 * kZ * std::sqrt(level * (1.0 - level) / kResamples) + 2.0 / kResamples;
}

double bca_level(double p0, double acceleration, double alpha) {
  const boost::math::normal standard;
  const double z0 = boost::math::quantile(standard, std::clamp(p0, 1e-12, 1.0 - 1e-12));
  const double shifted = z0 + boost::math::quantile(standard, alpha);
  return boost::math::cdf(standard, z0 + shifted / (1.0 - acceleration * shifted));
}

TEST(Bootstrap, PercentileAndBcaMatchScipyWithinMonteCarloError) {
  Rng data_rng(31);
  struct Case {
    BootstrapCI ours;
    std::string method;
    double band[4];  // levels: low end from..to, high end from..to
  };
  std::vector<Case> cases;
  nlohmann::json request;
  const std::vector<std::pair<std::string, Statistic>> statistics{
      {"mean", mean_statistic()}, {"median", median_statistic()}, {"iqm", iqm_statistic()}};
  Rng boot_rng(99);
  for (int n : {5, 8, 12, 20, 40})
    for (bool ties : {false, true})
      for (const auto& [name, statistic] : statistics)
        for (const char* method : {"percentile", "BCa"}) {
          const auto x = testing::draw_sample(data_rng, n, ties);
          BootstrapOptions options;
          options.resamples = kResamples;
          options.confidence = 0.95;
          options.method = std::string(method) == "BCa" ? BootstrapMethod::bca : BootstrapMethod::percentile;
          Case c{bootstrap_ci(x, statistic, boot_rng, options), method, {}};
          const double alpha = 0.025;
          double lo_from = c.ours.level_low, lo_to = c.ours.level_low;
          double hi_from = c.ours.level_high, hi_to = c.ours.level_high;
          if (options.method == BootstrapMethod::bca) {
            const boost::math::normal standard;
            const double p0 = boost::math::cdf(standard, c.ours.bias_z0);
            const double dp = kZ * std::sqrt(2.0) * 0.5 / std::sqrt(double(kResamples));
            lo_from = bca_level(p0 - dp, c.ours.acceleration, alpha);
            lo_to = bca_level(p0 + dp, c.ours.acceleration, alpha);
            hi_from = bca_level(p0 - dp, c.ours.acceleration, 1.0 - alpha);
            hi_to = bca_level(p0 + dp, c.ours.acceleration, 1.0 - alpha);
          }
          c.band[0] = std::max(0.0, std::min(lo_from, lo_to) - level_error(c.ours.level_low));
          c.band[1] = std::min(1.0, std::max(lo_from, lo_to) + level_error(c.ours.level_low));
          c.band[2] = std::max(0.0, std::min(hi_from, hi_to) - level_error(c.ours.level_high));
          c.band[3] = std::min(1.0, std::max(hi_from, hi_to) + level_error(c.ours.level_high));
          request["bootstrap"].push_back({{"x", x}, {"statistic", name}, {"method", method},
                                          {"n_resamples", kResamples}, {"confidence", 0.95},
                                          {"seed", cases.size()}, {"levels", c.band}});
          cases.push_back(c);
        }
  RLREPRO_SCIPY_OR_SKIP(scipy, request);
  int degenerate = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& r = cases[i].ours;
    const auto& ref = scipy["bootstrap"][i];
    SCOPED_TRACE(request["bootstrap"][i].dump().substr(0, 400));
    double scale = 0.0;
    for (double v : request["bootstrap"][i]["x"]) scale = std::max(scale, std::abs(v));
    EXPECT_NEAR(r.estimate, ref["estimate"].get<double>(), 1e-13 * scale);  // sums in another order
    if (ref["low"].is_null()) {
      // Every jackknife value equal (a median with ties): scipy's acceleration is 0/0 and its
      // interval NaN; ours takes the acceleration as 0 (no skewness information) and goes on.
      EXPECT_EQ(cases[i].method, "BCa");
      EXPECT_EQ(r.acceleration, 0.0);
      EXPECT_EQ(ref["acceleration"].get<double>(), 0.0);
      ++degenerate;
      continue;
    }
    const double q[4] = {ref["quantiles"][0], ref["quantiles"][1], ref["quantiles"][2], ref["quantiles"][3]};
    const double lo = ref["low"].get<double>(), hi = ref["high"].get<double>();
    // Ours and scipy's own interval end both lie in the band of scipy's replicates.
    EXPECT_LE(q[0], r.low);
    EXPECT_GE(q[1], r.low);
    EXPECT_LE(q[2], r.high);
    EXPECT_GE(q[3], r.high);
    EXPECT_LE(q[0], lo);
    EXPECT_GE(q[1], lo);
    EXPECT_LE(q[2], hi);
    EXPECT_GE(q[3], hi);
    if (cases[i].method == "BCa") {
      // The acceleration is a dimensionless ratio; where it is zero by symmetry both sides hold
      // rounding noise of order 1e-15, hence the absolute floor.
      const double a = ref["acceleration"].get<double>();
      EXPECT_NEAR(r.acceleration, a, 1e-9 * std::abs(a) + 1e-12);
      const double p0 = boost::math::cdf(boost::math::normal(), r.bias_z0);
      EXPECT_NEAR(p0, ref["p0"].get<double>(), kZ * std::sqrt(2.0) * 0.5 / std::sqrt(double(kResamples)));
    }
  }
  EXPECT_LE(degenerate, 6) << "too few cases compared";
}

TEST(Bootstrap, SameSeedSameIntervalAndBadInputFails) {
  const std::vector<double> x{1.0, 4.0, 2.0, 8.0, 5.0, 7.0};
  Rng a(1), b(1);
  const auto ca = bootstrap_ci(x, mean_statistic(), a), cb = bootstrap_ci(x, mean_statistic(), b);
  EXPECT_EQ(ca.low, cb.low);
  EXPECT_EQ(ca.high, cb.high);
  EXPECT_LT(ca.low, ca.estimate);
  EXPECT_GT(ca.high, ca.estimate);
  // A constant sample: every replicate equals the estimate, so the interval is that point.
  const std::vector<double> constant{2.0, 2.0, 2.0}, one{1.0};
  for (auto method : {BootstrapMethod::bca, BootstrapMethod::percentile}) {
    const auto c = bootstrap_ci(constant, mean_statistic(), a, {1000, 0.95, method});
    EXPECT_EQ(c.low, 2.0);
    EXPECT_EQ(c.high, 2.0);
  }
  // An estimate outside every replicate makes BCa's bias correction infinite: a clear error.
  int calls = 0;
  const Statistic first_call_off = [&calls](std::span<double> s) {
    return calls++ == 0 ? 1e9 : mean(std::span<const double>(s));
  };
  EXPECT_THROW(bootstrap_ci(x, first_call_off, a), Error);
  EXPECT_THROW(bootstrap_ci(one, mean_statistic(), a), Error);
  EXPECT_THROW(bootstrap_ci(x, mean_statistic(), a, {1000, 1.0, BootstrapMethod::bca}), Error);
}

// A user-supplied statistic goes through the same machinery: the jackknife acceleration of the
// sample variance against its definition computed by hand (leave-one-out variances).
TEST(Bootstrap, UserStatisticJackknifeAccelerationMatchesDefinition) {
  const std::vector<double> x{0.3, 1.7, 2.2, 5.9, 3.1, 0.8, 9.4};
  const Statistic variance = [](std::span<double> s) { return sample_variance(std::span<const double>(s)); };
  std::vector<double> theta;
  for (size_t i = 0; i < x.size(); ++i) {
    std::vector<double> rest;
    for (size_t j = 0; j < x.size(); ++j)
      if (j != i) rest.push_back(x[j]);
    theta.push_back(sample_variance(rest));
  }
  const double dot = mean(theta);
  double num = 0.0, den = 0.0;
  for (double t : theta) num += std::pow(dot - t, 3), den += std::pow(dot - t, 2);
  EXPECT_NEAR(jackknife_acceleration(x, variance), num / (6.0 * std::pow(den, 1.5)), 1e-14);
}

}  // namespace
}  // namespace rlrepro::stats
