// rlrepro bench update: updates/s of one off-policy learner, single-threaded, with its FLOPs and the
// plain-Eigen GEMM rate of the same shapes (impl/algos/common/update_bench.hpp).
#include <cstdio>
#include <iostream>

#include "algos/common/update_bench.hpp"
#include "command_registry.hpp"
#include "core/cpu_cache.hpp"
#include "core/error.hpp"
#include "train/algo_registry.hpp"

namespace {

struct BenchUpdateArgs {
  std::string algo = "sac";
  std::string hidden = "256,256";
  int batch = 256;
  std::vector<std::string> overrides;
  rlrepro::algos::UpdateBenchOptions opt;
};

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
  cmd->callback([a] {
    const auto cache = rlrepro::configure_eigen_caches();
    const rlrepro::AlgoEntry& entry = rlrepro::find_algo(a->algo);
    auto config = entry.make_config();
    if (config->params().has("hidden")) {
      config->params().set("hidden", a->hidden);
    } else {  // separate actor and critic sizes (td3, ddpg)
      config->params().set("actor_hidden", a->hidden);
      config->params().set("critic_hidden", a->hidden);
    }
    config->params().set("batch_size", std::to_string(a->batch));
    for (const auto& kv : a->overrides) config->params().set_assignment(kv);
    const auto r = rlrepro::algos::bench_update(
        [&](const rlrepro::Space& obs, const rlrepro::Space& act) { return entry.make(*config, obs, act, 1); }, a->opt);
    std::printf("algo %s, obs %d, act %d, hidden %s, batch %d, single thread (Eigen L2 %ld KiB)\n", a->algo.c_str(),
                a->opt.obs_dim, a->opt.action_dim, a->hidden.c_str(), a->batch, cache.l2 / 1024);
    std::printf("updates: %lld in %.2f s; fastest of 5 rounds: %.1f updates/s\n", static_cast<long long>(r.updates), r.seconds,
                r.updates_per_s);
    if (r.flops_per_update > 0) {
      std::printf("FLOPs per update: %.4g (%d GEMMs)\n", r.flops_per_update, r.gemm_count);
      std::printf("achieved: %.2f GFLOP/s; plain Eigen GEMMs of the same shapes: %.2f GFLOP/s (%.0f%%)\n", r.gflops,
                  r.gemm_gflops, 100.0 * r.gflops / r.gemm_gflops);
      std::printf("per CPU second of this thread: %.1f updates/s, %.2f GFLOP/s; GEMMs %.2f GFLOP/s\n",
                  r.updates_per_cpu_s, r.gflops_cpu, r.gemm_gflops_cpu);
    } else {
      std::printf("FLOPs per update: unknown (the agent does not report its GEMMs)\n");
    }
    std::printf("algo=%s updates_per_s=%.2f gflops=%.2f gemm_gflops=%.2f\n", a->algo.c_str(), r.updates_per_s, r.gflops,
                r.gemm_gflops);
  });
});

}  // namespace
