#pragma once
// The training loop as a component: set up from a spec, one env step at a time (act, observe,
// update, episode bookkeeping), evaluations on their schedule, and save/load of everything it holds.
// `train()` (trainer.hpp) is the run folder's file I/O around it; the learning tests drive it
// directly so that they can stop at the first evaluation that meets their threshold.
//
// The order of one step, which every curve depends on: the action (uniformly random for the
// agent's random_start_steps(), else the agent's exploring action), env.step, agent.observe,
// agent.update, then the episode's end and reset. Evaluations run in a separate env instance, with
// episode seeds fixed by the run seed and the evaluation's index.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "core/rng.hpp"
#include "envs/env.hpp"
#include "train/trainer.hpp"

namespace rlrepro {

class ArchiveReader;
class ArchiveWriter;

// Deterministic evaluation episodes' returns (population std, as the papers' scripts print it),
// mean length and the fraction that ended by termination rather than truncation.
struct EvalStats {
  double mean = 0, std = 0, min = 0, max = 0, length_mean = 0, terminated_fraction = 0;
};

// What one evaluation records: a row of curve.csv.
struct EvaluationRecord {
  int64_t step = 0;
  EvalStats eval;
  double train_return_mean = 0;  // NaN when no training episode ended since the last evaluation
  int64_t train_episodes = 0;
  std::vector<std::string> diagnostic_names;
  std::vector<double> diagnostics;  // means since the last evaluation, one per name
  double diagnostic(const std::string& name) const;  // by name; fails naming the missing one
};

class TrainingLoop {
 public:
  // Validates the spec (validate_train_spec), then builds the envs, the agent and the random streams. A
  // fresh loop resets the env for its first episode; one resumed from a checkpoint (written by
  // save) takes all of its state from it instead. A checkpoint of another spec, or with a loop state
  // this spec cannot have produced (a negative step, a wrong-sized observation), fails naming
  // `checkpoint_name`.
  explicit TrainingLoop(const TrainSpec& spec, const ArchiveReader* checkpoint = nullptr,
                        const std::string& checkpoint_name = "");
  ~TrainingLoop();
  TrainingLoop(const TrainingLoop&) = delete;
  TrainingLoop& operator=(const TrainingLoop&) = delete;

  const TrainSpec& spec() const { return spec_; }
  AgentConfig& config() { return *config_; }
  Agent& agent() { return *agent_; }
  const Env& env() const { return *env_; }
  const std::vector<std::string>& diagnostic_names() const { return diag_.names(); }

  int64_t step() const { return step_; }
  int64_t evaluations() const { return eval_index_; }
  int64_t episodes() const { return episodes_; }
  double last_eval_mean() const { return last_eval_mean_; }  // NaN before the first evaluation
  bool finished() const { return step_ >= spec_.steps; }
  // An evaluation is due at step 0, every eval_every steps and at the last step, once each: the
  // evaluations made so far are fewer than the schedule has reached.
  bool evaluation_due() const;

  // One env step and the agent's update. With a profile, its phases are timed into it. Throws
  // DivergenceError on a non-finite action.
  void step_once(TrainProfile* profile = nullptr);
  // The evaluation (agent's evaluation diagnostics, then the episodes), after which the
  // diagnostics and training-return accumulators start again.
  EvaluationRecord evaluate();

  // Everything above and in the agent and env, under "trainer." keys of a checkpoint.
  void save(ArchiveWriter& w) const;

 private:
  void load(const ArchiveReader& r, const std::string& name);

  TrainSpec spec_;
  std::string spec_text_;  // spec_.to_json().dump(): what a checkpoint must belong to
  std::unique_ptr<AgentConfig> config_;
  std::unique_ptr<Env> env_, eval_env_;
  std::unique_ptr<Agent> agent_;
  Rng explore_rng_;
  Diagnostics diag_;
  Vec obs_, action_;
  int64_t step_ = 0, eval_index_ = 0, episodes_ = 0, episode_length_ = 0;
  double episode_return_ = 0, train_return_sum_ = 0, last_eval_mean_;
  int64_t train_return_count_ = 0;  // training episodes finished since the last evaluation
};

// The spec's own errors (non-positive steps, schedule), before anything is built.
void validate_train_spec(const TrainSpec& spec);
// The registered algorithm's parameters with the spec's config file and overrides applied.
std::unique_ptr<AgentConfig> configure_algo(const TrainSpec& spec);

}  // namespace rlrepro
