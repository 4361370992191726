#pragma once
// The learning tests' driver of the real training loop (impl/train/training_loop.hpp, the one
// `rlrepro train` runs): same streams, schedule and evaluation as a run of the same spec, so a test
// that passes is a statement about `rlrepro train`. It only adds the stop at the first evaluation
// that meets the test's threshold ("within N steps"), which keeps the tests short.
#include <cstdint>

#include "core/cpu_cache.hpp"
#include "train/training_loop.hpp"

namespace rlrepro::testing {

// Runs spec until its last step; after each evaluation past step 0 calls done(record) and returns
// that evaluation's step as soon as done returns true. Returns -1 when none did.
template <typename Done>
int64_t train_until(const TrainSpec& spec, Done done) {
  configure_eigen_caches();
  TrainingLoop loop(spec);  // validates the spec itself
  if (loop.evaluation_due()) loop.evaluate();  // the untrained agent's, as train() records it
  while (!loop.finished()) {
    loop.step_once();
    if (loop.evaluation_due() && done(loop.evaluate())) return loop.step();
  }
  return -1;
}

// A spec with the learning tests' schedule: an evaluation of `episodes` episodes every 1,000 steps.
inline TrainSpec learning_spec(const std::string& algo, const std::string& env, uint64_t seed, int64_t max_steps,
                               int episodes, std::vector<std::string> overrides) {
  TrainSpec s;
  s.algo = algo;
  s.env = env;
  s.seed = seed;
  s.steps = max_steps;
  s.eval_every = 1000;
  s.eval_episodes = episodes;
  s.overrides = std::move(overrides);
  return s;
}

}  // namespace rlrepro::testing
