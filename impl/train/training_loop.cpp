#include "train/training_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "envs/registry.hpp"
#include "train/algo_registry.hpp"
#include "train/random_agent.hpp"

namespace rlrepro {

void validate_train_spec(const TrainSpec& spec) {
  if (spec.steps <= 0) fail("train: steps must be positive, got ", spec.steps);
  if (spec.eval_every <= 0) fail("train: eval_every must be positive, got ", spec.eval_every);
  if (spec.eval_episodes <= 0) fail("train: eval_episodes must be positive, got ", spec.eval_episodes);
  if (spec.checkpoint_every < 0) fail("train: checkpoint_every must be >= 0, got ", spec.checkpoint_every);
}

std::unique_ptr<AgentConfig> configure_algo(const TrainSpec& spec) {
  auto config = find_algo(spec.algo).make_config();
  if (!spec.config_file.empty()) config->params().apply_toml_file(spec.config_file);
  for (const auto& kv : spec.overrides) config->params().set_assignment(kv);
  return config;
}

double EvaluationRecord::diagnostic(const std::string& name) const {
  for (size_t i = 0; i < diagnostic_names.size(); ++i)
    if (diagnostic_names[i] == name) return diagnostics[i];
  fail("no diagnostic named '", name, "'");
}

namespace {

// Episode seeds depend only on the run seed and the evaluation's index, so a resumed run evaluates
// exactly the same episodes.
EvalStats run_evaluation(Agent& agent, Env& env, uint64_t run_seed, int64_t eval_index, int episodes) {
  std::vector<double> returns;
  double length_sum = 0;
  int terminated = 0;
  Vec action;
  for (int e = 0; e < episodes; ++e) {
    Rng seeder(run_seed, 0xE7A1000000ULL + static_cast<uint64_t>(eval_index) * 1000 + e);
    Vec obs = env.reset(seeder.next_u64());
    double ret = 0;
    int len = 0;
    while (true) {
      agent.act(obs, action, false);
      if (!action.allFinite()) throw DivergenceError("evaluation action");
      const StepResult r = env.step(action);
      ret += r.reward;
      ++len;
      if (r.terminated) ++terminated;
      if (r.terminated || r.truncated) break;
      obs = r.obs;
    }
    returns.push_back(ret);
    length_sum += len;
  }
  EvalStats s;
  double sum = 0;
  for (double r : returns) sum += r;
  s.mean = sum / episodes;
  double ss = 0;
  for (double r : returns) ss += (r - s.mean) * (r - s.mean);
  s.std = std::sqrt(ss / episodes);
  s.min = *std::min_element(returns.begin(), returns.end());
  s.max = *std::max_element(returns.begin(), returns.end());
  s.length_mean = length_sum / episodes;
  s.terminated_fraction = static_cast<double>(terminated) / episodes;
  return s;
}

// Adds the wall time of fn() to profile->*phase; just fn() without a profile.
template <typename Fn>
auto timed(TrainProfile* profile, double TrainProfile::*phase, Fn&& fn) {
  using clock = std::chrono::steady_clock;
  if (!profile) return fn();
  struct Add {
    TrainProfile* p;
    double TrainProfile::*f;
    clock::time_point t;
    ~Add() { p->*f += std::chrono::duration<double>(clock::now() - t).count(); }
  } add{profile, phase, clock::now()};
  return fn();
}

}  // namespace

TrainingLoop::TrainingLoop(const TrainSpec& spec, const ArchiveReader* checkpoint, const std::string& checkpoint_name)
    : spec_((validate_train_spec(spec), spec)),
      spec_text_(spec.to_json().dump()),
      config_(configure_algo(spec)),
      env_(make_env(spec.env, EnvOptions(spec.env_options))),
      eval_env_(make_env(spec.env, EnvOptions(spec.env_options))),
      explore_rng_(Rng(spec.seed).derive(2)),
      last_eval_mean_(std::nan("")) {
  // The run seed's streams: 1 the env's first reset, 2 the random start's actions, 3 the agent.
  const Rng root(spec.seed);
  agent_ = find_algo(spec.algo).make(*config_, env_->observation_space(), env_->action_space(), root.derive(3).next_u64());
  diag_ = Diagnostics(agent_->diagnostic_names());
  if (checkpoint)
    load(*checkpoint, checkpoint_name);
  else
    obs_ = env_->reset(root.derive(1).next_u64());
}

TrainingLoop::~TrainingLoop() = default;

bool TrainingLoop::evaluation_due() const {
  const int64_t scheduled = 1 + step_ / spec_.eval_every + (step_ == spec_.steps && step_ % spec_.eval_every != 0);
  return eval_index_ < scheduled;
}

void TrainingLoop::step_once(TrainProfile* prof) {
  timed(prof, &TrainProfile::act_s, [&] {
    if (step_ < agent_->random_start_steps()) {
      sample_uniform_action(env_->action_space(), explore_rng_, action_);
    } else {
      agent_->act(obs_, action_, true);
      if (!action_.allFinite()) throw DivergenceError("action");
    }
  });
  const StepResult r = timed(prof, &TrainProfile::env_s, [&] { return env_->step(action_); });
  agent_->observe({obs_, action_, r.reward, r.obs, r.terminated, r.truncated});
  ++step_;
  timed(prof, &TrainProfile::update_s, [&] { agent_->update(step_, diag_); });
  if (prof) ++prof->updates_called;
  episode_return_ += r.reward;
  ++episode_length_;
  if (r.terminated || r.truncated) {
    train_return_sum_ += episode_return_;
    ++train_return_count_;
    ++episodes_;
    episode_return_ = 0;
    episode_length_ = 0;
    obs_ = timed(prof, &TrainProfile::env_s, [&] { return env_->reset(); });
  } else {
    obs_ = r.obs;
  }
}

EvaluationRecord TrainingLoop::evaluate() {
  agent_->evaluation_diagnostics(diag_);
  EvaluationRecord rec;
  rec.step = step_;
  rec.eval = run_evaluation(*agent_, *eval_env_, spec_.seed, eval_index_, spec_.eval_episodes);
  rec.train_return_mean = train_return_count_ ? train_return_sum_ / train_return_count_ : std::nan("");
  rec.train_episodes = train_return_count_;
  rec.diagnostic_names = diag_.names();
  for (size_t i = 0; i < diag_.names().size(); ++i) rec.diagnostics.push_back(diag_.mean(static_cast<int>(i)));
  diag_.reset();
  train_return_sum_ = 0;
  train_return_count_ = 0;
  last_eval_mean_ = rec.eval.mean;
  ++eval_index_;
  return rec;
}

void TrainingLoop::save(ArchiveWriter& w) const {
  w.put_string("trainer.spec", spec_text_);
  agent_->save(w);
  const std::string env_state = env_->save_state();
  w.put_bytes("trainer.env_state", env_state.data(), env_state.size());
  put_rng_state(w, "trainer.explore_rng", explore_rng_.state());
  diag_.save(w, "trainer.diag");
  w.put_i64("trainer.step", step_);
  w.put_i64("trainer.eval_index", eval_index_);
  w.put_i64("trainer.episodes", episodes_);
  w.put_f64("trainer.episode_return", episode_return_);
  w.put_i64("trainer.episode_length", episode_length_);
  w.put_f64("trainer.train_return_sum", train_return_sum_);
  w.put_i64("trainer.train_return_count", train_return_count_);
  w.put_f64("trainer.last_eval_mean", last_eval_mean_);
  w.put_array("trainer.obs", obs_.data(), {static_cast<int64_t>(obs_.size())});
}

void TrainingLoop::load(const ArchiveReader& ck, const std::string& name) {
  if (ck.get_string("trainer.spec") != spec_text_) fail(name, " belongs to a different spec");
  agent_->load(ck);
  env_->load_state(ck.get_bytes("trainer.env_state"));
  explore_rng_.set_state(get_rng_state(ck, "trainer.explore_rng"));
  diag_.load(ck, "trainer.diag");
  step_ = ck.get_i64("trainer.step");
  eval_index_ = ck.get_i64("trainer.eval_index");
  episodes_ = ck.get_i64("trainer.episodes");
  episode_return_ = ck.get_f64("trainer.episode_return");
  episode_length_ = ck.get_i64("trainer.episode_length");
  train_return_sum_ = ck.get_f64("trainer.train_return_sum");
  train_return_count_ = ck.get_i64("trainer.train_return_count");
  last_eval_mean_ = ck.get_f64("trainer.last_eval_mean");
  const std::vector<double> saved_obs = ck.get_vector<double>("trainer.obs");
  obs_ = Eigen::Map<const Vec>(saved_obs.data(), static_cast<Eigen::Index>(saved_obs.size()));
  // A checkpoint that passed its checksum was written by us, but by which build and for what:
  // refuse values this spec cannot have produced rather than run from them (a negative step would
  // train for ever, a wrong-sized observation would be read past its end).
  const int64_t evals_max = spec_.steps / spec_.eval_every + 2;
  if (step_ < 0 || step_ >= spec_.steps || eval_index_ < 1 || eval_index_ > evals_max || episodes_ < 0 ||
      episode_length_ < 0 || episode_length_ > step_ || train_return_count_ < 0 ||
      obs_.size() != env_->observation_space().flat_dim())
    fail(name, ": its loop state (step ", step_, ", evaluation ", eval_index_, ", episode length ", episode_length_,
         ", observation of ", obs_.size(), " values) does not fit this spec (", spec_.steps, " steps, evaluations every ",
         spec_.eval_every, ", observations of ", env_->observation_space().flat_dim(), " values)");
}

}  // namespace rlrepro
