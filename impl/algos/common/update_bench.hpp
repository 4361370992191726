#pragma once
// `rlrepro bench update`: how fast one off-policy update runs, single-threaded, beside the rate of
// the same matrix shapes through the layers' GEMM (nn/gemm.hpp) alone, measured in the same run
// (the update's ceiling on this machine). Any Agent plugs in through a factory; its FLOPs are known when it implements
// HasUpdateCost (gemm_cost.hpp). The agent's replay is filled with random transitions first and
// update() is then called at an env step past every warm-up threshold, so each call performs the
// algorithm's regular update(s) for one env step.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "algos/agent.hpp"
#include "algos/common/gemm_cost.hpp"

namespace rlrepro::algos {

// One distinct GEMM shape of an update, timed alone: how many times the update performs it, and
// its rate through nn::gemm.
struct GemmShapeRate {
  GemmShape shape;
  int count = 0;
  double gflops = 0;  // on the schedule nn::gemm chooses
  // With UpdateBenchOptions::per_gemm_schedules: the rate under each forced schedule p (nn/gemm.hpp's
  // plan hook: bit 0 A read in place, bit 1 B read in place, bit 2 swapped), timed round-robin with
  // the chosen one so that all nine see the same load; empty otherwise.
  std::vector<double> schedule_gflops;
};

struct UpdateBenchResult {
  int64_t updates = 0;        // update() calls timed, all rounds
  double seconds = 0;
  double updates_per_s = 0;     // of the fastest round (updates and GEMMs alternate in rounds)
  double flops_per_update = 0;  // 0 when the agent does not report its GEMMs
  double gflops = 0;            // achieved: flops_per_update * updates_per_s / 1e9
  double gemm_gflops = 0;       // the update's GEMMs alone, through nn::gemm
  // The same three figures per second of this thread's CPU time (clock_gettime): on a shared,
  // oversubscribed machine wall time also counts the time other processes held the core.
  double updates_per_cpu_s = 0, gflops_cpu = 0, gemm_gflops_cpu = 0;
  int gemm_count = 0;
  // The same update with the layers' float products on Eigen's kernel (nn/float_products.hpp),
  // timed in the same rounds; 0 unless UpdateBenchOptions::compare_eigen.
  double eigen_updates_per_s = 0;
  std::vector<GemmShapeRate> per_gemm;  // filled when UpdateBenchOptions::per_gemm_seconds > 0
  // Inside the update (one more round of updates with an nn::GemmTally on): the share of its wall
  // time spent in nn::gemm, the rate of those calls, and their FLOPs per update as counted by gemm()
  // itself (equal to flops_per_update when the agent's UpdateCost lists every product it performs).
  double in_update_gemm_share = 0;
  double in_update_gemm_gflops = 0;
  double in_update_gemm_flops_per_update = 0;
  // The machine's single-core FP32 peak (nn/fma_peak.hpp), best of one short measurement per round
  // of the same rounds, so that the fractions of it compare figures taken under the same load.
  double peak_gflops = 0;
  const char* peak_what = "";  // the FMA loop measured (nn::FmaPeak::what)
};

struct UpdateBenchOptions {
  int obs_dim = 17;
  std::vector<int> obs_shape;   // non-empty: an image (C, H, W) observation instead of obs_dim
  int action_dim = 6;
  int discrete_actions = 0;     // > 0: Discrete(n) actions (the DQN family); action_dim is then unused
  int fill = 20000;             // random transitions observed before timing
  int warmup_updates = 20;
  double seconds = 3.0;         // timing budget of each of the two measurements (5 rounds)
  int64_t env_step = 1000000000;  // passed to update(): beyond any start phase
  uint64_t seed = 0;
  bool compare_eigen = false;   // also time the update on Eigen's product (the speed-up of our GEMM)
  double per_gemm_seconds = 0;  // > 0: also time each distinct GEMM shape alone, this long in all per shape
  bool per_gemm_schedules = false;  // and under each of the GEMM's eight forced schedules (same time in all)
};

using AgentFactory = std::function<std::unique_ptr<Agent>(const Space& obs, const Space& act)>;

UpdateBenchResult bench_update(const AgentFactory& make_agent, const UpdateBenchOptions& options);

}  // namespace rlrepro::algos
