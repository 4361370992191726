#include "stats/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rlrepro::stats {
namespace {

// Tolerances come from the binomial standard error of a rate measured over T trials,
// SE = sqrt(r (1 - r) / T); 4 SE leaves a false-failure chance of about 6e-5 per check.
constexpr int kTrials = 20000;

// N = 10 seeds: Welch's df is then about 17, where shifting a central t (Colas' formula) is a good
// stand-in for the noncentral t. At N = 2..3 the formula is off by up to ~5 points (see the report);
// that regime is covered below only for the false-positive bound.
TEST(Calibration, NullRateIsAlphaAndPowerMatchesColasAtTenSeeds) {
  CalibrationConfig config;
  config.seeds = 10;
  config.trials = kTrials;
  config.alpha = 0.05;
  config.effect = 1.0;
  config.seed = 12345;
  const auto r = run_calibration(config);
  const double se_alpha = std::sqrt(0.05 * 0.95 / kTrials);
  EXPECT_NEAR(r.false_positive_se, se_alpha, 1e-15);
  EXPECT_LE(std::abs(r.false_positive_rate - config.alpha), 4.0 * se_alpha) << r.false_positive_rate;
  EXPECT_LE(std::abs(r.false_negative_direction_rate - config.alpha), 4.0 * se_alpha) << r.false_negative_direction_rate;
  // The requirement is "within 5 points"; demand it with the Monte-Carlo error on top, so passing
  // means the true power is within 5 points of the formula, not merely that it might be.
  const double se_power = std::sqrt(r.power_measured * (1.0 - r.power_measured) / kTrials);
  EXPECT_LE(std::abs(r.power_measured - r.power_computed) + 4.0 * se_power, 0.05)
      << "measured " << r.power_measured << " computed " << r.power_computed;
  // Guard against a degenerate test (p always 1 would pass the null check): the effect must be seen.
  EXPECT_GT(r.power_measured, 0.5);
}

// With 3 seeds Welch's test is conservative (its df estimate is noisy), so only the bound matters:
// the verdict engine must not call a null claim reproduced more often than alpha.
TEST(Calibration, NullRateStaysWithinAlphaAtThreeSeeds) {
  CalibrationConfig config;
  config.seeds = 3;
  config.trials = kTrials;
  config.seed = 777;
  const auto r = run_calibration(config);
  const double se_alpha = std::sqrt(config.alpha * (1.0 - config.alpha) / kTrials);
  EXPECT_LE(r.false_positive_rate, config.alpha + 4.0 * se_alpha);
  EXPECT_LE(r.false_negative_direction_rate, config.alpha + 4.0 * se_alpha);
}

TEST(Calibration, SameSeedSameFigures) {
  CalibrationConfig config;
  config.trials = 500;
  const auto a = run_calibration(config), b = run_calibration(config);
  EXPECT_EQ(a.false_positive_rate, b.false_positive_rate);
  EXPECT_EQ(a.power_measured, b.power_measured);
}

}  // namespace
}  // namespace rlrepro::stats
