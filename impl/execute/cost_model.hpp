#pragma once
// Estimated wall-clock cost of a run, for `--dry-run` and the ETA. Measured throughput wins: the
// median env steps per wall second of the finished runs (final.json) of the same algorithm, env and
// settings (other seeds, other step counts). Without one, a small table of single-core figures per
// algorithm (documented in cost_model.cpp) is used.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "train/trainer.hpp"

namespace rlrepro::replicate {

// A table row: whole-run env steps per second on one core, on Eigen's product as the layers' float
// kernel, and the speed-up of our GEMM (nn/gemm.hpp) over it (sources in cost_model.cpp).
struct TableRate {
  double eigen_steps_per_second = 0;
  double gemm_speedup = 1;
};
TableRate table_rate(const std::string& algo);

// env steps per second on one core, including updates and evaluation overhead: the table's Eigen
// rate times the speed-up of our GEMM.
double table_steps_per_second(const std::string& algo);

class CostModel {
 public:
  // Reads every <runs_root>/<paper>/*/ (config.json + a complete final.json) it finds.
  static CostModel from_runs(const std::filesystem::path& paper_runs_dir);
  void add_measurement(const TrainSpec& spec, double steps_per_second);
  double steps_per_second(const TrainSpec& spec) const;
  bool measured(const TrainSpec& spec) const;
  double estimate_seconds(const TrainSpec& spec) const;
  // The same run on Eigen's product (the kernel before nn/gemm.hpp): the estimate times the
  // algorithm's GEMM speed-up from the table, so `--dry-run` can print the cost before and after.
  double eigen_estimate_seconds(const TrainSpec& spec) const;

 private:
  std::map<std::string, std::vector<double>> rates_;  // algo|env|settings -> steps/s of each finished run
};

std::string format_duration(double seconds);  // "1h 05m", "3m 20s", "12s"

}  // namespace rlrepro::replicate
