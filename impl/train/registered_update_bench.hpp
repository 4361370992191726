#pragma once
// `rlrepro bench update` on a registered algorithm (train/algo_registry.hpp), and the list of the four
// papers' off-policy learners that `bench update --papers` times and the update-bench test checks.
#include <string>
#include <vector>

#include "algos/common/update_bench.hpp"

namespace rlrepro {

// One learner of `bench update --papers`: its registered name, with its registered settings, on a
// MuJoCo-sized problem (17 observations, 6 actions) or, when `minatar`, a MinAtar-sized one
// (4 x 10 x 10 image, 6 discrete actions).
struct PaperLearner {
  const char* algo;
  bool minatar;
};
const std::vector<PaperLearner>& paper_off_policy_learners();

// Sets a MinAtar-sized problem on `opt` (the observation and action spaces of PaperLearner::minatar).
void use_minatar_problem(algos::UpdateBenchOptions& opt);

// bench_update on the registered algorithm `algo`, its parameters overridden by `sets` (key=value).
algos::UpdateBenchResult bench_registered_update(const std::string& algo, const std::vector<std::string>& sets,
                                                 const algos::UpdateBenchOptions& opt);

}  // namespace rlrepro
