#pragma once
// Calibration of the claim test on simulated runs: per-seed final returns drawn from Gaussians with
// realistic spread (RL returns typically vary 20-40% across seeds). Under the null both algorithms
// share one mean; a one-sided Welch test at alpha should then declare "better > worse"
// (reproduced) in about alpha of the trials, and "worse > better" (the opposite holds: not
// reproduced) in about alpha too. With a true difference of `effect` (in units of
// sqrt((s1^2 + s2^2)/2)) the rejection rate is the measured power, to set beside Colas' formula
// evaluated at the true standard deviations.
#include <cstdint>

namespace rlrepro::stats {

struct CalibrationConfig {
  int seeds = 10;           // per algorithm
  int trials = 10000;
  double alpha = 0.05;
  double effect = 1.0;      // true mean difference / sqrt((s1^2 + s2^2) / 2)
  uint64_t seed = 0;
  double mean_return = 1000.0;
  double std_better = 250.0;
  double std_worse = 350.0;
};

struct CalibrationResult {
  CalibrationConfig config;
  double false_positive_rate = 0.0;  // null holds, "better > worse" significant (false reproduced)
  double false_negative_direction_rate = 0.0;  // null holds, "worse > better" significant (false not reproduced)
  double false_positive_se = 0.0;    // binomial standard error at alpha: sqrt(alpha (1 - alpha) / trials)
  double power_measured = 0.0;
  double power_measured_se = 0.0;    // sqrt(M (1 - M) / trials)
  double power_computed = 0.0;       // Colas' formula with the true standard deviations
  double effect_in_return_units = 0.0;
};

CalibrationResult run_calibration(const CalibrationConfig& config);

}  // namespace rlrepro::stats
