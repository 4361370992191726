#include "train/external_program.hpp"
#include "train/trainer.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "algos/agent.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/peak_memory.hpp"
#include "core/rng.hpp"
#include "core/stop_signal.hpp"
#include "envs/registry.hpp"
#include "train/algo_registry.hpp"
#include "train/checkpoint_file.hpp"
#include "train/progress.hpp"
#include "train/training_loop.hpp"

namespace rlrepro {

namespace fs = std::filesystem;
using json = nlohmann::json;

json TrainSpec::to_json() const {
  return {{"algo", algo},
          {"env", env},
          {"seed", seed},
          {"steps", steps},
          {"eval_every", eval_every},
          {"eval_episodes", eval_episodes},
          {"checkpoint_every", checkpoint_every},
          {"env_options", env_options},
          {"config_file", config_file},
          {"overrides", overrides}};
}

// The one reader of a spec: config.json's "spec", `rlrepro train --spec FILE` (what the executors
// hand their runs) and hand-written spec files. algo and env are required; every other field
// defaults to TrainSpec's own value; an unknown key is an error (a misspelt field would otherwise
// be a silent default).
TrainSpec TrainSpec::from_json(const json& j) {
  if (!j.is_object()) fail("a train spec is a JSON object, got ", j.type_name());
  static const char* const known[] = {"algo",         "env",         "seed",        "steps",       "eval_every",
                                      "eval_episodes", "checkpoint_every", "env_options", "config_file", "overrides"};
  for (const auto& [key, value] : j.items())
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      fail("train spec: unknown field '", key, "' (fields: algo, env, seed, steps, eval_every, eval_episodes, "
           "checkpoint_every, env_options, config_file, overrides)");
  for (const char* required : {"algo", "env"})
    if (!j.contains(required)) fail("train spec: the field '", required, "' is required");
  TrainSpec s;
  auto read = [&j](const char* key, auto& field) {
    if (!j.contains(key)) return;
    using Field = std::decay_t<decltype(field)>;
    const json& v = j.at(key);
    // nlohmann converts 2.5 to 2 and -1 to 2^64 - 1 without a word: integers must be written as such.
    if constexpr (std::is_integral_v<Field>) {
      if (!v.is_number_integer() || (std::is_unsigned_v<Field> && !v.is_number_unsigned()))
        fail("train spec: field '", key, "' must be ", std::is_unsigned_v<Field> ? "a non-negative integer" : "an integer",
             ", got ", v.dump());
    }
    try {
      field = v.get<Field>();
    } catch (const json::exception&) {
      fail("train spec: field '", key, "' has the wrong type (", v.type_name(), ")");
    }
  };
  read("algo", s.algo);
  read("env", s.env);
  read("seed", s.seed);
  read("steps", s.steps);
  read("eval_every", s.eval_every);
  read("eval_episodes", s.eval_episodes);
  read("checkpoint_every", s.checkpoint_every);
  read("env_options", s.env_options);
  read("config_file", s.config_file);
  read("overrides", s.overrides);
  return s;
}

json TrainResult::to_json() const {
  return {{"status", status},
          {"env_steps", env_steps},
          {"final_eval_return", final_eval_return},
          {"wall_s", wall_s},
          {"message", message}};
}

TrainResult TrainResult::from_json(const json& j) {
  TrainResult r;
  r.status = j.value("status", "complete");
  r.env_steps = j.value("env_steps", int64_t{0});
  r.final_eval_return = j.value("final_eval_return", 0.0);
  r.wall_s = j.value("wall_s", 0.0);
  r.message = j.value("message", "");
  return r;
}

namespace {

std::string fmt(double v) { return number_text_17g(v); }

// One curve.csv row of an evaluation. Appended piece by piece: GCC 12 warns (-Wrestrict, a false
// positive) on chains of "," + string.
std::string curve_row(const EvaluationRecord& rec) {
  std::string row = std::to_string(rec.step);
  auto field = [&row](const std::string& v) {
    row += ',';
    row += v;
  };
  field(fmt(rec.eval.mean));
  field(fmt(rec.eval.std));
  field(fmt(rec.eval.min));
  field(fmt(rec.eval.max));
  field(fmt(rec.eval.length_mean));
  field(fmt(rec.train_return_mean));
  field(std::to_string(rec.train_episodes));
  for (double d : rec.diagnostics) field(fmt(d));
  row += '\n';
  return row;
}

}  // namespace

json resolved_algo_params(const TrainSpec& spec) {
  if (spec.algo == kExternalAlgo) return external_params(spec);
  return configure_algo(spec)->params().to_json();
}

std::unique_ptr<Agent> load_trained_agent(const fs::path& run_dir, std::string* env_name) {
  const fs::path config_path = run_dir / "config.json", agent_path = run_dir / "agent.bin";
  if (!fs::exists(config_path)) fail(run_dir.string(), ": no config.json (not a run folder)");
  if (!fs::exists(agent_path))
    fail(run_dir.string(), ": no agent.bin; train the run with --save-agent to keep its final agent");
  const json config = json::parse(read_file(config_path));
  const TrainSpec spec = TrainSpec::from_json(config.at("spec"));
  const AlgoEntry& algo = find_algo(spec.algo);
  auto agent_config = algo.make_config();
  agent_config->params().apply_json(config.at("algo_params"), config_path.string());
  auto env = make_env(spec.env, EnvOptions(spec.env_options));
  auto agent = algo.make(*agent_config, env->observation_space(), env->action_space(), 0);
  agent->load(ArchiveReader::open(agent_path));
  if (env_name) *env_name = spec.env;
  return agent;
}

TrainResult train(const TrainSpec& spec, const fs::path& dir, const TrainOptions& options) {
  validate_train_spec(spec);
  if (spec.algo == kExternalAlgo) return run_external(spec, dir, options, options.working_dir);
  const fs::path final_path = dir / "final.json";
  const CheckpointPaths ckpt(dir / "checkpoint.bin");
  const fs::path config_path = dir / "config.json";
  const json spec_json = spec.to_json();

  if (options.resume && fs::exists(final_path)) {
    TrainResult r = TrainResult::from_json(json::parse(read_file(final_path)));
    r.message = "already complete";
    return r;
  }
  if (fs::exists(config_path)) {
    const json old = json::parse(read_file(config_path));
    if (old.at("spec") != spec_json)
      fail(dir.string(), " holds a run of a different spec; use another --out or delete it");
    if (!options.resume && (ckpt.any_exists() || fs::exists(final_path)))
      fail(dir.string(), " already holds this run; pass --resume to continue it or delete the folder");
  }
  fs::create_directories(dir);

  std::optional<OpenedCheckpoint> opened;
  if (options.resume) opened = open_checkpoint(ckpt);
  if (opened && !opened->fallback_reason.empty())
    std::fprintf(stderr, "[train] warning: %s; resuming from %s instead (one checkpoint interval earlier)\n",
                 opened->fallback_reason.c_str(), opened->used.string().c_str());
  TrainingLoop loop(spec, opened ? &opened->archive : nullptr, opened ? opened->used.string() : "");
  const Env& env = loop.env();

  json config_json = {{"spec", spec_json},
                      {"algo_params", loop.config().params().to_json()},
                      {"env",
                       {{"observation_dim", env.observation_space().flat_dim()},
                        {"action_dim", env.action_space().is_discrete() ? env.action_space().n
                                                                        : env.action_space().flat_dim()},
                        {"discrete_actions", env.action_space().is_discrete()},
                        {"dt", env.dt()},
                        {"max_episode_steps", env.max_episode_steps()}}},
                      {"build", build_info_json()}};
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  config_json["host"] = host;
  write_file_atomic(config_path, config_json.dump(2) + "\n");

  // The file side of the loop: the curve and timing texts and the wall time of earlier sessions
  // travel in the checkpoint beside the loop's own state.
  std::string curve = "env_step,eval_return_mean,eval_return_std,eval_return_min,eval_return_max,eval_length_mean,"
                      "train_return_mean,train_episodes";
  for (const auto& n : loop.diagnostic_names()) {
    curve += ',';
    curve += n;
  }
  curve += '\n';
  std::string timing = "env_step,wall_s,env_steps_per_s,peak_rss_kib\n";
  double wall_before = 0;
  if (opened) {
    const ArchiveReader& ck = opened->archive;
    wall_before = ck.get_f64("trainer.wall_s");
    if (!(wall_before >= 0)) fail(opened->used.string(), ": its wall time ", wall_before, " is not a duration");
    curve = ck.get_string("trainer.curve");
    timing = ck.get_string("trainer.timing");
    write_file_atomic(dir / "curve.csv", curve);
    write_file_atomic(dir / "timing.csv", timing);
  }

  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const int64_t session_start_step = loop.step();
  Progress progress(spec.algo + " on " + spec.env + " seed " + std::to_string(spec.seed), spec.steps, loop.step(),
                    options.progress, options.progress_interval_s);

  TrainResult result;
  TrainProfile* const prof = options.profile;
  using clock = std::chrono::steady_clock;
  auto record_evaluation = [&] {
    struct Timed {  // counted on every way out, a throwing evaluation included
      TrainProfile* p;
      clock::time_point t;
      ~Timed() {
        if (p) p->evaluation_s += std::chrono::duration<double>(clock::now() - t).count();
      }
    } timed{prof, clock::now()};
    const EvaluationRecord rec = loop.evaluate();
    curve += curve_row(rec);
    const double w = wall();
    const double rate = w > wall_before ? (rec.step - session_start_step) / (w - wall_before) : 0.0;
    timing += std::to_string(rec.step);
    timing += ',';
    timing += fmt(w);
    timing += ',';
    timing += fmt(rate);
    timing += ',';
    // Of this process: a resumed run's first rows count only what the resumed session used.
    timing += std::to_string(peak_resident_kib());
    timing += '\n';
    write_file_atomic(dir / "curve.csv", curve);
    write_file_atomic(dir / "timing.csv", timing);
    progress.evaluation(rec.step, rec.eval.mean, rec.eval.std);
  };
  auto checkpoint_now = [&] {
    ArchiveWriter w;
    loop.save(w);
    w.put_f64("trainer.wall_s", wall());
    w.put_string("trainer.curve", curve);
    w.put_string("trainer.timing", timing);
    rlrepro::write_checkpoint(ckpt, w);
  };
  // Leaves the loop as a killed run would (no final.json), after a checkpoint to resume from.
  auto stop_here = [&](const std::string& why) {
    result.status = "interrupted";
    result.message = cat(why, " at step ", loop.step());
    result.env_steps = loop.step();
    result.wall_s = wall();
    progress.finish(result.status, loop.step());
  };

  const auto loop_start = clock::now();
  try {
    if (loop.evaluation_due()) record_evaluation();
    while (!loop.finished()) {
      loop.step_once(prof);
      const int64_t step = loop.step();
      if (loop.evaluation_due()) record_evaluation();
      if (spec.checkpoint_every > 0 && step % spec.checkpoint_every == 0 && !loop.finished()) {
        checkpoint_now();
        if (step == options.stop_after_checkpoint_at) {
          stop_here("stopped after the checkpoint (testing aid)");
          return result;
        }
      }
      if (options.stop_on_signal && stop_requested() && !loop.finished()) {
        checkpoint_now();
        stop_here(cat("checkpointed on signal ", stop_requested()));
        return result;
      }
      progress.tick(step);
    }
    result.status = "complete";
  } catch (const IoError& e) {
    // The machine's fault (disk full, ...): no final.json, so a rerun resumes from the checkpoint
    // that the failed write left in place.
    stop_here(cat("could not write the run's files: ", e.what()));
    result.status = "io-error";
    return result;
  } catch (const DivergenceError& e) {
    result.status = "diverged";
    result.message = cat("step ", loop.step(), ": ", e.what());
  } catch (const Error& e) {
    result.status = "failed";
    result.message = cat("step ", loop.step(), ": ", e.what());
  }
  result.env_steps = loop.step();
  result.final_eval_return = loop.last_eval_mean();
  result.wall_s = wall();
  if (prof) prof->total_s = std::chrono::duration<double>(clock::now() - loop_start).count();
  json final_json = result.to_json();
  final_json["train_episodes"] = loop.episodes();
  final_json["evaluations"] = loop.evaluations();
  write_file_atomic(final_path, final_json.dump(2) + "\n");
  if (result.status == "complete" && options.save_agent) {
    ArchiveWriter w;
    loop.agent().save(w);
    w.write(dir / "agent.bin");
  }
  if (result.status == "complete") ckpt.remove_all();
  progress.finish(result.status, loop.step());
  return result;
}

}  // namespace rlrepro
