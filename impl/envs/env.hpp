#pragma once
// The environment interface: Gymnasium's semantics (reset(seed) -> obs; step(a) -> obs, reward,
// terminated, truncated, info) so that numbers can be compared with the wider ecosystem.
// Environments never know who acts in them. Observations and actions are float64 vectors, as in
// Gymnasium's MuJoCo envs; image-like observations (MinAtar) are flattened channel-major and
// `observation_space().shape` gives their (C, H, W).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/image.hpp"

namespace rlrepro {

using Vec = Eigen::VectorXd;

struct Space {
  enum class Kind { Box, Discrete };
  Kind kind = Kind::Box;
  std::vector<int> shape;  // Box: dims (flattened size = product); Discrete: {}
  Vec low, high;           // Box bounds (may hold +-inf)
  int n = 0;               // Discrete: number of actions

  int flat_dim() const;    // Box: product of shape; Discrete: 1
  static Space box(Vec low, Vec high);
  static Space box(std::vector<int> shape, double low, double high);
  static Space discrete(int n);
  bool is_discrete() const { return kind == Kind::Discrete; }
};

class Rng;
// The one uniformly random action of a space: uniform over a Box (finite bounds required: an
// infinite bound is an error naming it, never a silent stand-in range) or over Discrete(n). The
// training loop's random start, the random agent, `rlrepro env` rollouts and the MuJoCo step
// benchmark's action table all draw through it.
void sample_uniform_action(const Space& space, Rng& rng, Vec& action);

// Per-term reward decomposition and other per-step facts (Gymnasium's info dict, numbers only).
// Entries keep their order and names across steps, so a caller may index them once.
using StepInfo = std::vector<std::pair<std::string, double>>;

struct StepResult {
  const Vec& obs;
  double reward;
  bool terminated;
  bool truncated;
  const StepInfo& info;
};

// Options given by name (reward weights, reset noise scale, ...). Each env reads what it knows and
// calls `check_all_used` so that a misspelt option is an error naming it, never silently ignored.
class EnvOptions {
 public:
  EnvOptions() = default;
  explicit EnvOptions(std::map<std::string, double> values) : values_(std::move(values)) {}
  void set(const std::string& key, double v) { values_[key] = v; }
  double get(const std::string& key, double fallback) const;
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  void check_all_used(const std::string& env_name) const;  // throws Error listing unknown keys
  const std::map<std::string, double>& values() const { return values_; }

 private:
  std::map<std::string, double> values_;
  mutable std::map<std::string, bool> used_;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const std::string& name() const = 0;
  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;
  // Seeds the env's own generator and starts an episode; the same seed gives the same episode.
  virtual const Vec& reset(uint64_t seed) = 0;
  // Starts the next episode with the generator as it stands (Gymnasium's reset() without a seed).
  virtual const Vec& reset() = 0;
  // Validates the action (dimension, finiteness, discrete range) and throws an Error that names the
  // env and the step. Time limits report truncated, never terminated.
  virtual StepResult step(const Vec& action) = 0;
  virtual double dt() const = 0;
  virtual int max_episode_steps() const = 0;
  virtual int frame_skip() const { return 1; }
  // Steps taken in the current episode.
  virtual int episode_step() const = 0;
  // The MJCF text the env loaded; empty for envs that are not MuJoCo models.
  virtual std::string model_xml() const { return {}; }
  // An RGB frame of the current state; envs that cannot draw throw an Error saying so.
  virtual Image render(int width, int height);
  // For `env bench`: the rate (env steps per second) of the bare simulator doing one env step's
  // work on this env's model (MuJoCo: frame_skip raw mj_step calls), timed over `steps` steps.
  // Negative when the env has no separate simulator to compare with.
  virtual double bench_raw_steps_per_s(int /*steps*/) { return -1.0; }
  // Everything needed to continue the current episode bit-identically (simulator state, the env's
  // generator, counters), as an opaque blob: training checkpoints may fall mid-episode.
  virtual std::string save_state() const = 0;
  virtual void load_state(const std::string& bytes) = 0;
};

}  // namespace rlrepro
