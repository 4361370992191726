// rlrepro bench update-ppo: PPO's update, single-threaded. `bench update` drives off-policy learners
// (it fills replay through observe() alone and calls update() at one env step); PPO needs act()
// before every observe() and updates only on a full rollout, so it is timed here: one PPO iteration
// (n_epochs x n_steps / batch minibatch steps) on a rollout of random transitions, beside plain
// Eigen float GEMMs of the same shapes measured in the same run.
#include <chrono>
#include <cstdio>

#include <Eigen/Core>

#include "algos/ppo/ppo_agent.hpp"
#include "command_registry.hpp"
#include "core/cpu_cache.hpp"
#include "core/rng.hpp"
#include "nn/float_products.hpp"
#include "nn/fma_peak.hpp"
#include "nn/gemm.hpp"
#include "train/algo_registry.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Args {
  std::string algo = "ppo";
  int obs = 17, act = 6, batch = 64;
  std::string hidden = "64,64";
  double seconds = 3.0;
  bool eigen = false;
  std::vector<std::string> overrides;
};

rlrepro::cli::CommandRegistrar reg("bench", 31, [](CLI::App& parent) {
  auto a = std::make_shared<Args>();
  auto* cmd = parent.add_subcommand("update-ppo", "PPO minibatch steps/s (one full iteration at a time) beside the GEMM rate of its shapes");
  cmd->add_option("--algo", a->algo, "ppo (other configurations by --set, e.g. the D3QN/PPO/SAC study's hidden 256,256 and init=pytorch)")->default_val("ppo");
  cmd->add_option("--obs", a->obs, "Observation dimension")->default_val(17);
  cmd->add_option("--act", a->act, "Action dimension")->default_val(6);
  cmd->add_option("--hidden", a->hidden, "Hidden layer sizes")->default_val("64,64");
  cmd->add_option("--batch", a->batch, "Minibatch size")->default_val(64);
  cmd->add_option("--seconds", a->seconds, "Seconds of timing for each measurement")->default_val(3.0);
  cmd->add_option("--set", a->overrides, "Further parameter key=value (repeatable)");
  cmd->add_flag("--eigen", a->eigen,
                "Every other iteration's update runs with the layers' float products on Eigen's kernel; print the "
                "speed-up of ours");
  cmd->callback([a] {
    Eigen::setNbThreads(1);
    rlrepro::configure_eigen_caches();
    const rlrepro::AlgoEntry& entry = rlrepro::find_algo(a->algo);
    auto config = entry.make_config();
    config->params().set("hidden", a->hidden);
    config->params().set("batch_size", std::to_string(a->batch));
    for (const auto& kv : a->overrides) config->params().set_assignment(kv);
    const auto& s = dynamic_cast<rlrepro::algos::PpoConfig&>(*config).settings;
    const rlrepro::Space obs_space = rlrepro::Space::box(std::vector<int>{a->obs}, -INFINITY, INFINITY);
    const rlrepro::Space act_space = rlrepro::Space::box(std::vector<int>{a->act}, -1.0, 1.0);
    auto agent = entry.make(*config, obs_space, act_space, 1);
    rlrepro::Rng rng(0, 77);
    rlrepro::Vec obs = rlrepro::Vec::Zero(a->obs), next = obs, action;
    rlrepro::Diagnostics diag(agent->diagnostic_names());
    const int per_iter = s.n_epochs * ((s.n_steps + s.batch_size - 1) / s.batch_size);
    // Collection (act + observe) and the update are timed apart.
    double collect_s = 0, update_s = 0, eigen_update_s = 0;
    long iterations = 0, timed = 0, eigen_timed = 0;
    int64_t t = 0;
    while (update_s < a->seconds || timed < 2 || (a->eigen && eigen_timed < 2)) {
      auto t0 = Clock::now();
      for (int i = 0; i < s.n_steps; ++i, ++t) {
        agent->act(obs, action, true);
        for (int j = 0; j < a->obs; ++j) next[j] = rng.normal();
        agent->observe({obs, action, rng.normal(), next, t % 1000 == 999, false});
        obs = next;
      }
      const double c = since(t0);
      // Iteration 0 warms up (on ours); iterations 2, 4, ... run on Eigen's kernel when compared.
      const bool eigen_turn = a->eigen && iterations > 0 && iterations % 2 == 0;
      double u;
      {
        const rlrepro::nn::ScopedFloatProducts kernel(eigen_turn ? rlrepro::nn::FloatProducts::eigen
                                                                 : rlrepro::nn::FloatProducts::gemm);
        t0 = Clock::now();
        agent->update(t, diag);
        u = since(t0);
      }
      if (iterations++ == 0) continue;
      if (eigen_turn) {
        eigen_update_s += u;
        ++eigen_timed;
      } else {
        collect_s += c;
        update_s += u;
        ++timed;
      }
    }
    const double steps_per_s = double(timed * per_iter) / update_s;
    const auto cost = dynamic_cast<rlrepro::algos::HasUpdateCost&>(*agent).update_cost();
    // The same shapes through the layers' GEMM alone (nn/gemm.hpp), on their own operands.
    std::vector<Eigen::MatrixXf> A, B, C;
    for (const auto& g : cost.gemms) {
      A.push_back(Eigen::MatrixXf::Random(g.lhs_transposed ? g.k : g.m, g.lhs_transposed ? g.m : g.k));
      B.push_back(Eigen::MatrixXf::Random(g.rhs_transposed ? g.n : g.k, g.rhs_transposed ? g.k : g.n));
      C.push_back(Eigen::MatrixXf::Zero(g.m, g.n));
    }
    auto gemms = [&] {
      for (size_t i = 0; i < cost.gemms.size(); ++i) {
        const auto& g = cost.gemms[i];
        using rlrepro::nn::Trans;
        rlrepro::nn::gemm(g.lhs_transposed ? Trans::yes : Trans::no, g.rhs_transposed ? Trans::yes : Trans::no, g.m,
                          g.n, g.k, A[i].data(), int(A[i].rows()), B[i].data(), int(B[i].rows()), C[i].data(), g.m,
                          g.rhs_transposed);
      }
    };
    for (int k = 0; k < 20; ++k) gemms();
    long rounds = 0;
    auto t0 = Clock::now();
    do {
      gemms();
      ++rounds;
    } while (since(t0) < a->seconds);
    const double gemm_gflops = cost.flops() * double(rounds) / since(t0) / 1e9;
    const double gflops = cost.flops() * steps_per_s / 1e9;
    std::printf("algo %s, obs %d, act %d, hidden %s, minibatch %d, rollout %d, epochs %d, single thread\n",
                a->algo.c_str(), a->obs, a->act, a->hidden.c_str(), s.batch_size, s.n_steps, s.n_epochs);
    std::printf("%ld iterations timed: update %.3f s per iteration (%d minibatch steps), collection (act+observe) "
                "%.1f us per env step\n", timed, update_s / timed, per_iter, 1e6 * collect_s / double(timed * s.n_steps));
    const rlrepro::nn::FmaPeak peak = rlrepro::nn::measure_fma_peak();
    std::printf("FLOPs per minibatch step: %.4g (%zu GEMMs); achieved %.2f GFLOP/s (%.2f of the %.1f GFLOP/s peak); "
                "the same GEMMs alone %.2f GFLOP/s (%.2f of peak)\n",
                cost.flops(), cost.gemms.size(), gflops, gflops / peak.gflops, peak.gflops, gemm_gflops,
                gemm_gflops / peak.gflops);
    std::printf("algo=%s updates_per_s=%.2f gflops=%.2f gemm_gflops=%.2f", a->algo.c_str(), steps_per_s, gflops,
                gemm_gflops);
    if (a->eigen) {
      const double eigen_steps_per_s = double(eigen_timed * per_iter) / eigen_update_s;
      std::printf(" eigen_updates_per_s=%.2f speedup_over_eigen=%.3f", eigen_steps_per_s,
                  steps_per_s / eigen_steps_per_s);
    }
    std::printf("\n");
  });
});

}  // namespace
