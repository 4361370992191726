// rlrepro bench train: where the wall time of one training run goes (update, env, acting,
// evaluation, everything else), single-threaded, beside (number of updates x the time of one
// update) measured by `bench update` in the same process: how close the run is to the cost of its
// updates alone. The run is real (rlrepro train's loop, into a scratch folder that is removed).
// --eigen runs the same training a second time with the layers' float products on Eigen's kernel
// (nn/float_products.hpp) and prints the whole run's speed-up of ours (the cost table's factors).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "algos/common/update_bench.hpp"
#include "command_registry.hpp"
#include "core/error.hpp"
#include "envs/registry.hpp"
#include "nn/float_products.hpp"
#include "train/algo_registry.hpp"
#include "train/trainer.hpp"

namespace {

struct BenchTrainArgs {
  rlrepro::TrainSpec spec;
  double update_seconds = 3.0;
  bool eigen = false;
};

rlrepro::cli::CommandRegistrar reg("bench", 40, [](CLI::App& parent) {
  auto a = std::make_shared<BenchTrainArgs>();
  auto* cmd = parent.add_subcommand("train", "Split a training run's time into update, env, acting, evaluation, rest");
  cmd->add_option("--algo", a->spec.algo, "Algorithm")->default_val("sac");
  cmd->add_option("--env", a->spec.env, "Environment")->default_val("Hopper-v4");
  cmd->add_option("--steps", a->spec.steps, "Environment steps")->default_val(100000);
  cmd->add_option("--eval-every", a->spec.eval_every, "Evaluate every K env steps")->default_val(10000);
  cmd->add_option("--eval-episodes", a->spec.eval_episodes, "Episodes per evaluation")->default_val(10);
  cmd->add_option("--seed", a->spec.seed, "Run seed")->default_val(0);
  cmd->add_option("--set", a->spec.overrides, "Algorithm parameter key=value (repeatable)");
  cmd->add_option("--update-seconds", a->update_seconds, "Timing budget of the separate update benchmark")
      ->default_val(3.0);
  cmd->add_flag("--eigen", a->eigen,
                "Run the same training again on Eigen's product as the layers' float kernel and print the whole run's "
                "speed-up of ours");
  cmd->callback([a] {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("rlrepro_bench_train_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    rlrepro::TrainProfile prof;
    rlrepro::TrainOptions opt;
    opt.progress = rlrepro::ProgressMode::Quiet;
    opt.profile = &prof;
    const rlrepro::TrainResult r = rlrepro::train(a->spec, dir, opt);
    fs::remove_all(dir);
    if (r.status != "complete") rlrepro::fail("bench train: the run ended ", r.status, ": ", r.message);
    double eigen_total_s = 0;
    if (a->eigen) {
      const rlrepro::nn::ScopedFloatProducts kernel(rlrepro::nn::FloatProducts::eigen);
      rlrepro::TrainProfile eigen_prof;
      opt.profile = &eigen_prof;
      const rlrepro::TrainResult re = rlrepro::train(a->spec, dir, opt);
      fs::remove_all(dir);
      if (re.status != "complete") rlrepro::fail("bench train: the run on Eigen's product ended ", re.status);
      eigen_total_s = eigen_prof.total_s;
    }

    // One update alone, on the run's own spaces and settings.
    auto env = rlrepro::make_env(a->spec.env);
    const rlrepro::AlgoEntry& entry = rlrepro::find_algo(a->spec.algo);
    auto config = entry.make_config();
    for (const auto& kv : a->spec.overrides) config->params().set_assignment(kv);
    rlrepro::algos::UpdateBenchOptions ub;
    ub.seconds = a->update_seconds;
    ub.obs_shape = env->observation_space().shape;
    ub.obs_dim = env->observation_space().flat_dim();
    if (env->action_space().is_discrete()) ub.discrete_actions = env->action_space().n;
    else ub.action_dim = env->action_space().flat_dim();
    // The update bench drives off-policy learners (replay filled through observe() alone); an
    // on-policy learner (PPO: act() before every observe()) refuses it, and its run is split without.
    double per_update = 0;
    std::string no_update_bench;
    try {
      const auto u = rlrepro::algos::bench_update(
          [&](const rlrepro::Space& o, const rlrepro::Space& ac) { return entry.make(*config, o, ac, 1); }, ub);
      per_update = 1.0 / u.updates_per_s;
    } catch (const std::exception& e) {
      no_update_bench = e.what();
    }
    const auto agent = entry.make(*config, env->observation_space(), env->action_space(), 1);
    const int64_t updating_steps = std::max<int64_t>(0, a->spec.steps - agent->random_start_steps());

    auto row = [&](const char* what, double s) {
      std::printf("  %-44s %9.2f s  %5.1f%%\n", what, s, 100.0 * s / prof.total_s);
    };
    std::printf("%s on %s, %lld steps (evaluation every %lld steps, %d episodes), single thread\n",
                a->spec.algo.c_str(), a->spec.env.c_str(), static_cast<long long>(a->spec.steps),
                static_cast<long long>(a->spec.eval_every), a->spec.eval_episodes);
    row("updates (agent->update)", prof.update_s);
    row("env steps and resets", prof.env_s);
    row("acting (policy forward, sampling, random start)", prof.act_s);
    row("evaluations (episodes on a separate env)", prof.evaluation_s);
    row("everything else (replay, bookkeeping, files)", prof.other_s());
    row("total", prof.total_s);
    if (per_update > 0) {
      std::printf("one update alone (bench update, same settings and spaces): %.3f ms\n", 1e3 * per_update);
      std::printf("steps x update time: %lld x %.3f ms = %.2f s -> run / that = %.3f\n",
                  static_cast<long long>(a->spec.steps), 1e3 * per_update, a->spec.steps * per_update,
                  prof.total_s / (a->spec.steps * per_update));
      std::printf("updating steps (after the random start, %lld) x update time = %.2f s -> run / that = %.3f\n",
                  static_cast<long long>(updating_steps), updating_steps * per_update,
                  updating_steps > 0 ? prof.total_s / (updating_steps * per_update) : 0.0);
    } else {
      std::printf("one update alone: not measured (%s; `bench update-ppo` times PPO's update)\n",
                  no_update_bench.c_str());
    }
    if (a->eigen)
      std::printf("the same run on Eigen's product: %.2f s -> ours/Eigen (whole run) %.3f\n", eigen_total_s,
                  eigen_total_s / prof.total_s);
    std::printf("seconds_per_100k_steps=%.2f update_share=%.3f", prof.total_s * 1e5 / double(a->spec.steps),
                prof.update_s / prof.total_s);
    if (per_update > 0) std::printf(" run_over_steps_x_update=%.3f", prof.total_s / (a->spec.steps * per_update));
    if (a->eigen) std::printf(" eigen_total_s=%.2f run_speedup_over_eigen=%.3f", eigen_total_s, eigen_total_s / prof.total_s);
    std::printf("\n");
  });
});

}  // namespace
