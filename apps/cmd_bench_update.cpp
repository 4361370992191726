// rlrepro bench update: updates/s of one off-policy learner, single-threaded, with its FLOPs, the
// rate of the same shapes through the layers' GEMM alone, and both as fractions of the machine's
// FP32 peak measured between the same rounds (impl/algos/common/update_bench.hpp). --papers runs
// every off-policy algorithm of the four papers with its own registered settings (network, batch) on a MuJoCo-sized
// (17 observations, 6 actions) or MinAtar-sized (4 x 10 x 10, 6 actions) problem. --eigen also
// times each update with Eigen's product as the layers' float kernel and prints the speed-up. A last
// round times the GEMM calls inside the update (nn/gemm_tally.hpp): their share of it and their rate.
#include <cstdio>
#include <iostream>

#include "algos/common/update_bench.hpp"
#include "command_registry.hpp"
#include "core/cpu_cache.hpp"
#include "core/error.hpp"
#include "train/algo_registry.hpp"
#include "train/registered_update_bench.hpp"

namespace {

struct BenchUpdateArgs {
  std::string algo = "sac";
  std::string hidden = "256,256";
  int batch = 256;
  bool papers = false;
  std::vector<std::string> overrides;
  rlrepro::algos::UpdateBenchOptions opt;
};

void print_result(const std::string& algo, const rlrepro::algos::UpdateBenchResult& r) {
  const double peak = r.peak_gflops;
  std::printf("single-core FP32 peak in the same rounds (%s, fastest of 5, between the update chunks): %.1f GFLOP/s; "
              "every fraction below is of it\n",
              r.peak_what, peak);
  std::printf("updates: %lld in %.2f s; fastest of 5 rounds: %.1f updates/s\n", static_cast<long long>(r.updates),
              r.seconds, r.updates_per_s);
  if (r.flops_per_update > 0) {
    std::printf("FLOPs per update: %.4g (%d GEMMs)\n", r.flops_per_update, r.gemm_count);
    std::printf("achieved: %.2f GFLOP/s = %.2f of the %.1f GFLOP/s peak; the update's GEMMs alone: %.2f GFLOP/s = %.2f "
                "of peak (the update reaches %.0f%% of them)\n",
                r.gflops, r.gflops / peak, peak, r.gemm_gflops, r.gemm_gflops / peak, 100.0 * r.gflops / r.gemm_gflops);
    std::printf("per CPU second of this thread: %.1f updates/s, %.2f GFLOP/s; GEMMs %.2f GFLOP/s\n", r.updates_per_cpu_s,
                r.gflops_cpu, r.gemm_gflops_cpu);
  } else {
    std::printf("FLOPs per update: unknown (the agent does not report its GEMMs)\n");
  }
  if (r.in_update_gemm_share > 0)
    std::printf("inside the update (one more round, timing each nn::gemm call): its GEMMs take %.1f%% of its time, at "
                "%.2f GFLOP/s = %.2f of peak; the other %.1f%% is the rest of the update (optimiser, activations, "
                "losses, sampling); gemm() counted %.4g FLOPs per update\n",
                100.0 * r.in_update_gemm_share, r.in_update_gemm_gflops, r.in_update_gemm_gflops / peak,
                100.0 * (1.0 - r.in_update_gemm_share), r.in_update_gemm_flops_per_update);
  if (!r.per_gemm.empty()) {
    std::printf("its GEMM shapes, each alone (op m x n x k, times per update, GFLOP/s, of peak, share of the update's "
                "GEMM FLOPs):\n");
    for (const auto& g : r.per_gemm)
      std::printf("  %c%c %5d x %5d x %5d  x%-2d %8.1f %6.2f %6.1f%%\n", g.shape.lhs_transposed ? 'T' : 'N',
                  g.shape.rhs_transposed ? 'T' : 'N', g.shape.m, g.shape.n, g.shape.k, g.count, g.gflops, g.gflops / peak,
                  100.0 * g.count * g.shape.flops() / r.flops_per_update);
    if (!r.per_gemm.front().schedule_gflops.empty()) {
      std::printf("the same shapes under each forced schedule of nn::gemm (GFLOP/s; p: bit 0 A read in place, bit 1 B "
                  "in place, bit 2 swapped; a layout that forbids reading in place packs), round-robin with the "
                  "chosen one:\n  %-20s %7s", "shape", "chosen");
      for (int p = 0; p < 8; ++p) std::printf("   p=%d", p);
      std::printf("  chosen/best\n");
      for (const auto& g : r.per_gemm) {
        char shape[32];
        std::snprintf(shape, sizeof shape, "%c%c %dx%dx%d", g.shape.lhs_transposed ? 'T' : 'N',
                      g.shape.rhs_transposed ? 'T' : 'N', g.shape.m, g.shape.n, g.shape.k);
        std::printf("  %-20s %7.1f", shape, g.gflops);
        double best = g.gflops;
        for (double s : g.schedule_gflops) {
          std::printf(" %6.1f", s);
          best = std::max(best, s);
        }
        std::printf("  %5.2f\n", g.gflops / best);
      }
    }
  }
  if (r.eigen_updates_per_s > 0)
    std::printf("the same update on Eigen's product (in the same rounds): %.1f updates/s; ours/Eigen %.2f\n",
                r.eigen_updates_per_s, r.updates_per_s / r.eigen_updates_per_s);
  std::printf("algo=%s updates_per_s=%.2f gflops=%.2f gemm_gflops=%.2f peak_fraction=%.3f gemm_peak_fraction=%.3f",
              algo.c_str(), r.updates_per_s, r.gflops, r.gemm_gflops, r.gflops / peak, r.gemm_gflops / peak);
  std::printf(" peak_gflops=%.2f", peak);
  std::printf(" in_update_gemm_share=%.3f in_update_gemm_peak_fraction=%.3f", r.in_update_gemm_share,
              r.in_update_gemm_gflops / peak);
  if (r.eigen_updates_per_s > 0)
    std::printf(" eigen_updates_per_s=%.2f speedup_over_eigen=%.3f", r.eigen_updates_per_s,
                r.updates_per_s / r.eigen_updates_per_s);
  std::printf("\n");
}

rlrepro::cli::CommandRegistrar reg("bench", 30, [](CLI::App& parent) {
  auto a = std::make_shared<BenchUpdateArgs>();
  auto* cmd = parent.add_subcommand("update", "Updates/s of an off-policy learner beside the GEMM rate of its shapes");
  cmd->add_option("--algo", a->algo, "Algorithm (sac, sac-v1, sac-per, td3, ddpg, ...)")->default_val("sac");
  cmd->add_option("--obs", a->opt.obs_dim, "Observation dimension")->default_val(17);
  cmd->add_option("--act", a->opt.action_dim, "Action dimension")->default_val(6);
  cmd->add_option("--discrete", a->opt.discrete_actions, "Discrete(n) actions instead of a Box (dqn, ddqn, dueling, d3qn)")
      ->default_val(0);
  cmd->add_option("--hidden", a->hidden, "Hidden layer sizes (the algorithm's 'hidden' key)")->default_val("256,256");
  cmd->add_option("--batch", a->batch, "Minibatch size (the algorithm's 'batch_size' key)")->default_val(256);
  cmd->add_option("--seconds", a->opt.seconds, "Seconds of timing for the update and for the GEMMs")->default_val(3.0);
  cmd->add_option("--set", a->overrides, "Further algorithm parameter key=value (repeatable)");
  cmd->add_flag("--eigen", a->opt.compare_eigen,
                "Also time the update with the layers' float products on Eigen's kernel, in the same rounds, and print "
                "the speed-up of ours");
  cmd->add_option("--per-gemm", a->opt.per_gemm_seconds,
                  "Also time each distinct GEMM shape of the update alone, this many seconds per shape")
      ->default_val(0.0);
  cmd->add_flag("--schedules", a->opt.per_gemm_schedules,
                "With --per-gemm: also under each of the GEMM's eight forced schedules (which operand is packed, "
                "normal or swapped), to check the schedule it chooses");
  cmd->add_flag("--papers", a->papers,
                "Every off-policy algorithm of the four papers with its registered settings (ignores --algo, --hidden, "
                "--batch)");
  cmd->callback([a] {
    const auto cache = rlrepro::configure_eigen_caches();
    if (a->papers) {
      std::printf("(each row's fractions: of the peak measured in its own rounds, column 'peak')\n");
      std::printf("%-14s %-10s %10s %12s %10s %8s %10s %8s %9s %7s%s\n", "algo", "problem", "updates/s", "FLOP/update",
                  "GFLOP/s", "of peak", "GEMMs", "of peak", "in GEMMs", "peak", a->opt.compare_eigen ? "   Eigen/s ours/Eigen" : "");
      for (const auto& e : rlrepro::paper_off_policy_learners()) {
        rlrepro::algos::UpdateBenchOptions opt = a->opt;
        if (e.minatar) rlrepro::use_minatar_problem(opt);
        const auto r = rlrepro::bench_registered_update(e.algo, {}, opt);
        std::printf("%-14s %-10s %10.1f %12.4g %10.2f %8.2f %10.2f %8.2f %8.1f%% %7.1f", e.algo,
                    e.minatar ? "4x10x10/6" : "17/6", r.updates_per_s, r.flops_per_update, r.gflops,
                    r.gflops / r.peak_gflops, r.gemm_gflops, r.gemm_gflops / r.peak_gflops,
                    100.0 * r.in_update_gemm_share, r.peak_gflops);
        if (r.eigen_updates_per_s > 0)
          std::printf(" %9.1f %9.2f", r.eigen_updates_per_s, r.updates_per_s / r.eigen_updates_per_s);
        std::printf("\n");
        std::fflush(stdout);
      }
      return;
    }
    std::vector<std::string> sets;
    const auto probe = rlrepro::find_algo(a->algo).make_config();
    if (probe->params().has("hidden")) {
      sets.push_back("hidden=" + a->hidden);
    } else {  // separate actor and critic sizes (td3, ddpg)
      sets.push_back("actor_hidden=" + a->hidden);
      sets.push_back("critic_hidden=" + a->hidden);
    }
    sets.push_back("batch_size=" + std::to_string(a->batch));
    for (const auto& kv : a->overrides) sets.push_back(kv);
    const auto r = rlrepro::bench_registered_update(a->algo, sets, a->opt);
    std::printf("algo %s, obs %d, act %d, hidden %s, batch %d, single thread (Eigen L2 %ld KiB)\n", a->algo.c_str(),
                a->opt.obs_dim, a->opt.action_dim, a->hidden.c_str(), a->batch, cache.l2 / 1024);
    print_result(a->algo, r);
  });
});

}  // namespace
