#include "execute/cost_model.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "stats/descriptive.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;

TableRate table_rate(const std::string& algo) {
  // Eigen rates: whole-run env steps/s on one core of the 2-core AMD EPYC development machine
  // (Zen 3, AVX2) with Eigen's product as the layers' float kernel: an off-policy update at 256-256 /
  // batch 256 near 90 updates/s there; spac on InvertedPendulum-v4 about 200 steps/s on an idle
  // core; spac-mixture on the multi-goal worlds 300-1100 steps/s; the DQN family on MinAtar with
  // d3qn-sac-per's settings 4700-6000 steps/s.
  // Speed-ups: this build (our GEMM; on an AVX-512 machine AVX-512 in the GEMM only, see the top
  // CMakeLists.txt) over an all-AVX-512 build on Eigen's product, on the 2-core AVX-512 AMD EPYC of
  // issue 23 (FP32 peak 207-216 GFLOP/s by `rlrepro bench nn`), 2026-12-18, a shared machine whose
  // rates drift by 10-15% within an hour. Each is (a) our GEMM over Eigen's product in one
  // all-AVX-512 process (the switch of nn/float_products.hpp) times (b) this build over that one,
  // timed alternately in one sitting. (a): off-policy learners on MuJoCo-sized problems, the median
  // of three `bench update --papers --eigen` sittings (sac 1.53, sac-v1 1.51, sac-per 1.49, td3
  // 1.49, ddpg 1.50, spac 1.51, eac 1.43; their runs spend ~97% of the time in updates); whole runs
  // by `bench train ... --eigen`: spac-mixture on MultiGoal-v0 1.22, dqn 1.17 and d3qn 1.14 on
  // MinAtar-Breakout-v0 with d3qn-sac-per's settings, ppo on Hopper-v4 1.00 (7% of its time in
  // updates, 80% in the simulator). (b): `bench update` of sac and eac 0.96 (taken for every
  // learner above, spac-mixture included), a whole dqn run 0.85 (its non-GEMM work, vectorised by
  // Eigen, weighs more), ppo 1.00. Algorithms not listed count as sac.
  // The DQN family's then gained (c), the build of 9d1b53c (im2col with compile-time kernel size,
  // 8a62a75; subnormals flushed in the optimiser steps, 9d1b53c) over that of 4a04f67, whole 100k-step
  // runs on MinAtar-Breakout-v0 with d3qn-sac-per's full settings, the two builds side by side on the
  // two cores and swapped each round (tools/ab_speed.sh, 4 rounds, 2026-12-25; the median round's
  // speed-up, or the fastest rounds' ratio where lower): dqn 1.378, ddqn 1.453, dueling 1.357, d3qn
  // 1.405, so their entries are (a) x (b) x (c). The same measurement of sac and eac on Hopper-v4
  // (30k-step runs, 2 rounds: 1.012-1.026 and 0.986-1.100) is within the machine's noise, so theirs
  // stay as they were. A 100k-step run is 1% of the paper's 10M: how the flush's share changes later
  // in training is not measured.
  static const std::map<std::string, TableRate> table = {
      {"random", {20000.0, 1.0}},      {"ppo", {2000.0, 1.00}},         {"sac", {180.0, 1.47}},
      {"sac-v1", {150.0, 1.45}},       {"sac-per", {180.0, 1.43}},      {"spac", {200.0, 1.45}},
      {"spac-mixture", {500.0, 1.17}}, {"eac", {90.0, 1.37}},           {"td3", {280.0, 1.43}},
      {"ddpg", {250.0, 1.44}},         {"dqn", {5000.0, 1.38}},         {"ddqn", {5000.0, 1.45}},
      {"dueling", {5000.0, 1.32}},     {"d3qn", {4800.0, 1.36}},
  };
  const auto it = table.find(algo);
  return it == table.end() ? table.at("sac") : it->second;
}

double table_steps_per_second(const std::string& algo) {
  const TableRate r = table_rate(algo);
  return r.eigen_steps_per_second * r.gemm_speedup;
}

CostModel CostModel::from_runs(const fs::path& dir) {
  CostModel m;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return m;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path run = entry.path();
    try {
      // Only finished runs count: an interrupted off-policy run stopped during its random warm-up
      // measures the simulator alone (tens of times faster than the whole run).
      if (!fs::exists(run / "config.json") || !fs::exists(run / "final.json")) continue;
      const auto final_json = nlohmann::json::parse(read_file(run / "final.json"));
      if (final_json.value("status", "") != "complete") continue;
      const double steps = final_json.value("env_steps", 0.0);
      const double wall = final_json.value("wall_s", 0.0);
      if (steps <= 0 || wall <= 0) continue;
      const auto config = nlohmann::json::parse(read_file(run / "config.json"));
      m.add_measurement(TrainSpec::from_json(config.at("spec")), steps / wall);
    } catch (const std::exception&) {
      continue;  // an unreadable old run only loses its measurement
    }
  }
  return m;
}

namespace {
std::string cost_key(const TrainSpec& spec) {
  std::string key = spec.algo + "|" + spec.env;
  for (const auto& o : spec.overrides) key += "|" + o;
  for (const auto& [k, v] : spec.env_options) key += "|" + k + "=" + std::to_string(v);
  return key;
}
}  // namespace

void CostModel::add_measurement(const TrainSpec& spec, double sps) { rates_[cost_key(spec)].push_back(sps); }

bool CostModel::measured(const TrainSpec& spec) const { return rates_.count(cost_key(spec)) > 0; }

double CostModel::steps_per_second(const TrainSpec& spec) const {
  const auto it = rates_.find(cost_key(spec));
  if (it == rates_.end()) return table_steps_per_second(spec.algo);
  // The median, so that one run slowed by a suspended machine or a parallel build does not
  // stretch every estimate of its group.
  return stats::median(it->second);
}

double CostModel::estimate_seconds(const TrainSpec& spec) const {
  return static_cast<double>(spec.steps) / steps_per_second(spec);
}

double CostModel::eigen_estimate_seconds(const TrainSpec& spec) const {
  return estimate_seconds(spec) * table_rate(spec.algo).gemm_speedup;
}

std::string format_duration(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh %02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm %02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace rlrepro::replicate
