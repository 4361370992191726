#pragma once
// The contract between the training loop and every learner. Algorithms never know which paper
// runs them or which env they act in beyond its spaces; the loop never knows how they learn.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/param_set.hpp"
#include "envs/env.hpp"

namespace rlrepro {

struct Transition {
  const Vec& obs;
  const Vec& action;
  double reward;
  const Vec& next_obs;  // the true next observation, also when the episode was truncated
  bool terminated;      // the MDP ended: no bootstrap
  bool truncated;       // a time limit cut the episode: bootstrap from next_obs
};

// Per-update quantities (losses, mean Q, alpha, entropy, TD-error statistics, ...), averaged over
// the updates between two evaluations and written beside each evaluation in curve.csv. The names
// are fixed when the agent is built, so curve.csv has the same columns from its first row.
class Diagnostics {
 public:
  explicit Diagnostics(std::vector<std::string> names = {})
      : names_(std::move(names)), sum_(names_.size(), 0.0), count_(names_.size(), 0) {}
  int index(std::string_view name) const {
    for (size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<int>(i);
    fail("no diagnostic named '", name, "'; this agent declares ", names_.size(), " (diagnostic_names())");
  }
  // By name, not by position: the column a value lands in cannot drift from the name declared for it.
  // A handful of short string compares per update; no allocation.
  void add(std::string_view name, double v) {
    const int i = index(name);
    sum_[i] += v;
    ++count_[i];
  }
  double mean(int i) const { return count_[i] ? sum_[i] / count_[i] : std::nan(""); }
  void reset() {
    std::fill(sum_.begin(), sum_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0);
  }
  const std::vector<std::string>& names() const { return names_; }
  void save(ArchiveWriter& w, const std::string& prefix) const {
    w.put_array(prefix + ".sum", sum_.data(), {static_cast<int64_t>(sum_.size())});
    w.put_array(prefix + ".count", count_.data(), {static_cast<int64_t>(count_.size())});
  }
  void load(const ArchiveReader& r, const std::string& prefix) {
    r.get_array(prefix + ".sum", sum_.data(), {static_cast<int64_t>(sum_.size())});
    r.get_array(prefix + ".count", count_.data(), {static_cast<int64_t>(count_.size())});
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> sum_;
  std::vector<int64_t> count_;
};

// Thrown by an agent when a loss, a parameter or an output stops being finite. The loop records
// status "diverged" with the step and the quantity; a run is never silently continued.
struct DivergenceError : Error {
  std::string quantity;
  explicit DivergenceError(std::string what_diverged)
      : Error(what_diverged + " is not finite"), quantity(std::move(what_diverged)) {}
};

// Hyperparameters of one algorithm: a struct of defaults from the source paper, bound by name in
// a ParamSet so that --set and TOML files can change them and config.json can print them.
class AgentConfig {
 public:
  virtual ~AgentConfig() = default;
  virtual ParamSet& params() = 0;
};

class Agent {
 public:
  virtual ~Agent() = default;
  // explore = true while training (sampling or noise), false for evaluation (deterministic).
  virtual void act(const Vec& obs, Vec& action, bool explore) = 0;
  // Called after every env step with what happened.
  virtual void observe(const Transition& t) = 0;
  // Called after observe() at every env step: run whatever updates are due (none, one or many).
  virtual void update(int64_t env_step, Diagnostics& diag) = 0;
  // Env steps at the start taken with uniformly random actions instead of act().
  virtual int64_t random_start_steps() const { return 0; }
  virtual std::vector<std::string> diagnostic_names() const { return {}; }
  // Extra quantities computed at each evaluation (e.g. mean max-Q over held-out states).
  virtual void evaluation_diagnostics(Diagnostics& /*diag*/) {}
  // Everything needed for a bit-identical resume: networks, optimisers, replay, RNGs, counters.
  virtual void save(ArchiveWriter& w) const = 0;
  virtual void load(const ArchiveReader& r) = 0;
};

}  // namespace rlrepro
