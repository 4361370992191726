#include "stats/calibration.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "stats/power.hpp"
#include "stats/welch.hpp"

namespace rlrepro::stats {

CalibrationResult run_calibration(const CalibrationConfig& config) {
  if (config.seeds < 2) fail("calibration: --seeds must be at least 2, got ", config.seeds);
  if (config.trials < 1) fail("calibration: --trials must be positive, got ", config.trials);
  if (!(config.alpha > 0.0 && config.alpha < 0.5)) fail("calibration: --alpha must lie in (0, 0.5), got ", config.alpha);
  if (!(config.effect >= 0.0) || !std::isfinite(config.effect))
    fail("calibration: --effect must be a nonnegative number, got ", config.effect);
  if (!(config.std_better > 0.0 && config.std_worse > 0.0)) fail("calibration: standard deviations must be positive");

  CalibrationResult r;
  r.config = config;
  r.effect_in_return_units =
      config.effect * std::sqrt((config.std_better * config.std_better + config.std_worse * config.std_worse) / 2.0);

  const size_t n = static_cast<size_t>(config.seeds);
  std::vector<double> better(n), worse(n);
  const Rng root(config.seed);
  const auto rejection_rates = [&](uint64_t stream, double shift, int& greater, int& less) {
    Rng rng = root.derive(stream);
    greater = less = 0;
    for (int trial = 0; trial < config.trials; ++trial) {
      for (double& v : better) v = rng.normal(config.mean_return + shift, config.std_better);
      for (double& v : worse) v = rng.normal(config.mean_return, config.std_worse);
      const double p = welch_t_test(better, worse, Alternative::greater).p;
      // One-sided p for "less" is 1 - p for a continuous statistic.
      greater += p < config.alpha;
      less += (1.0 - p) < config.alpha;
    }
  };
  const double trials = config.trials;
  int greater = 0, less = 0;
  rejection_rates(0, 0.0, greater, less);
  r.false_positive_rate = greater / trials;
  r.false_negative_direction_rate = less / trials;
  r.false_positive_se = std::sqrt(config.alpha * (1.0 - config.alpha) / trials);

  rejection_rates(1, r.effect_in_return_units, greater, less);
  r.power_measured = greater / trials;
  r.power_measured_se = std::sqrt(r.power_measured * (1.0 - r.power_measured) / trials);
  r.power_computed = welch_power(r.effect_in_return_units, config.std_better, config.std_worse, config.seeds, config.alpha);
  return r;
}

}  // namespace rlrepro::stats
