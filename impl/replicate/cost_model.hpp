#pragma once
// Estimated wall-clock cost of a run, for `--dry-run` and the ETA. Measured throughput wins: the
// timing.csv of earlier runs of the same algorithm, env and settings (other seeds, other step
// counts). Without one, a small table of single-core figures per algorithm (documented in
// cost_model.cpp) is used.
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "train/trainer.hpp"

namespace rlrepro::replicate {

// env steps per second on one core of this machine, including updates and evaluation overhead.
double table_steps_per_second(const std::string& algo);

class CostModel {
 public:
  // Reads every <runs_root>/<paper>/*/ (config.json + timing.csv) it finds.
  static CostModel from_runs(const std::filesystem::path& paper_runs_dir);
  void add_measurement(const TrainSpec& spec, double steps_per_second);
  double steps_per_second(const TrainSpec& spec) const;
  bool measured(const TrainSpec& spec) const;
  double estimate_seconds(const TrainSpec& spec) const;

 private:
  std::map<std::string, std::pair<double, int>> sums_;  // algo|env|settings -> (sum, count)
};

std::string format_duration(double seconds);  // "1h 05m", "3m 20s", "12s"

}  // namespace rlrepro::replicate
