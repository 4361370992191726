// rlrepro train: one training run into a run folder (see impl/train/trainer.hpp for its files).
#include <iostream>

#include "command_registry.hpp"
#include "replicate/engine.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/stop_signal.hpp"
#include "train/trainer.hpp"

namespace {

struct TrainArgs {
  rlrepro::TrainSpec spec;
  std::string spec_file;
  std::string out;
  bool resume = false;
  bool quiet = false;
  bool save_agent = false;
  bool stop_on_usr1 = false;
  std::vector<std::string> env_opts;
  int64_t stop_after_checkpoint_at = -1;
};

std::map<std::string, double> parse_env_options(const std::vector<std::string>& items) {
  std::map<std::string, double> out;
  for (const auto& kv : items) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) rlrepro::fail("--env-opt expects key=value, got '", kv, "'");
    try {
      size_t used = 0;
      const std::string v = kv.substr(eq + 1);
      out[kv.substr(0, eq)] = std::stod(v, &used);
      if (used != v.size()) throw std::invalid_argument(v);
    } catch (const std::logic_error&) {
      rlrepro::fail("--env-opt ", kv.substr(0, eq), ": value must be a number, got '", kv.substr(eq + 1), "'");
    }
  }
  return out;
}

rlrepro::cli::CommandRegistrar reg("", 20, [](CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train one agent on one environment into a run folder");
  // The spec's fields and their defaults are TrainSpec's (train/trainer.hpp); --spec reads the
  // whole spec from a JSON file instead, as the executors hand it to their runs.
  const rlrepro::TrainSpec defaults;
  auto* spec_file = cmd->add_option("--spec", a->spec_file,
                                    "JSON file of the whole spec (the fields of config.json's \"spec\"; algo and env "
                                    "required, the rest default); excludes the spec's own options")
                        ->check(CLI::ExistingFile);
  std::vector<CLI::Option*> spec_options = {
      cmd->add_option("--algo", a->spec.algo, "Algorithm name"),
      cmd->add_option("--env", a->spec.env, "Environment name (rlrepro env list)"),
      cmd->add_option("--seed", a->spec.seed, "Run seed")->default_val(defaults.seed),
      cmd->add_option("--steps", a->spec.steps, "Environment steps")->default_val(defaults.steps),
      cmd->add_option("--eval-every", a->spec.eval_every, "Evaluate every K env steps")->default_val(defaults.eval_every),
      cmd->add_option("--eval-episodes", a->spec.eval_episodes, "Deterministic episodes per evaluation")
          ->default_val(defaults.eval_episodes),
      cmd->add_option("--checkpoint-every", a->spec.checkpoint_every, "Checkpoint every M env steps (0: never)")
          ->default_val(defaults.checkpoint_every),
      cmd->add_option("--config", a->spec.config_file, "TOML file of algorithm parameters")->check(CLI::ExistingFile),
      cmd->add_option("--set", a->spec.overrides, "Algorithm parameter key=value (repeatable)"),
      cmd->add_option("--env-opt", a->env_opts, "Environment option key=value (repeatable)")};
  for (auto* o : spec_options) spec_file->excludes(o);
  cmd->add_option("--out", a->out, "Run folder")->required();
  cmd->add_flag("--resume", a->resume, "Continue from the folder's checkpoint (no-op when complete)");
  cmd->add_flag("--quiet", a->quiet, "No progress output");
  cmd->add_flag("--save-agent", a->save_agent, "Keep the final agent in agent.bin (for env render --policy)");
  cmd->add_flag("--stop-on-usr1", a->stop_on_usr1,
                "Also checkpoint and stop on SIGUSR1 (SIGTERM and SIGINT always do; exit status 75)");
  cmd->add_option("--stop-after-checkpoint-at", a->stop_after_checkpoint_at,
                  "Testing aid: stop like a killed run right after the checkpoint at this step")
      ->group("");
  cmd->callback([a] {
    if (!a->spec_file.empty()) {
      const std::string text = rlrepro::read_file(a->spec_file);
      try {
        a->spec = rlrepro::TrainSpec::from_json(nlohmann::json::parse(text));
      } catch (const nlohmann::json::exception& e) {
        rlrepro::fail(a->spec_file, ": not JSON: ", e.what());
      } catch (const rlrepro::Error& e) {
        rlrepro::fail(a->spec_file, ": ", e.what());
      }
    } else {
      if (a->spec.algo.empty() || a->spec.env.empty()) rlrepro::fail("train: give --algo and --env, or --spec FILE");
      a->spec.env_options = parse_env_options(a->env_opts);
    }
    rlrepro::TrainOptions opt;
    opt.resume = a->resume;
    opt.progress = a->quiet ? rlrepro::ProgressMode::Quiet : rlrepro::ProgressMode::Auto;
    opt.stop_after_checkpoint_at = a->stop_after_checkpoint_at;
    opt.save_agent = a->save_agent;
    // An external program's command runs in the source tree (its paths are relative to it).
    try {
      opt.working_dir = rlrepro::replicate::locate_source_dir();
    } catch (const rlrepro::Error&) {
      opt.working_dir = std::filesystem::current_path();
    }
    // A cluster's preemption (SIGTERM, or SIGUSR1 ahead of a time limit) or Ctrl-C: checkpoint and
    // leave with kInterruptedExit, so `--resume` continues the run bit for bit.
    opt.stop_on_signal = true;
    if (a->stop_on_usr1) rlrepro::catch_stop_signals({SIGTERM, SIGINT, SIGUSR1});
    else rlrepro::catch_stop_signals({SIGTERM, SIGINT});
    const auto r = rlrepro::train(a->spec, a->out, opt);
    std::cout << r.to_json().dump() << "\n";
    if (r.status == "diverged" || r.status == "failed") throw CLI::RuntimeError(3);
    if (r.status == "io-error") {
      std::cerr << "rlrepro: error: " << r.message << "\n";
      throw CLI::RuntimeError(rlrepro::kIoErrorExit);
    }
    if (r.status == "interrupted" && a->stop_after_checkpoint_at < 0) throw CLI::RuntimeError(rlrepro::kInterruptedExit);
  });
});

}  // namespace
