#include "train/registered_update_bench.hpp"

#include "train/algo_registry.hpp"

namespace rlrepro {

const std::vector<PaperLearner>& paper_off_policy_learners() {
  static const std::vector<PaperLearner> learners = {
      {"sac", false},  {"sac-v1", false},       {"sac-per", false}, {"td3", false},
      {"ddpg", false}, {"ddpg-original", false}, {"spac", false},    {"spac-mixture", false},
      {"eac", false},  {"dqn-minatar", true},    {"d3qn-minatar", true}};
  return learners;
}

void use_minatar_problem(algos::UpdateBenchOptions& opt) {
  opt.obs_shape = {4, 10, 10};
  opt.discrete_actions = 6;
}

algos::UpdateBenchResult bench_registered_update(const std::string& algo, const std::vector<std::string>& sets,
                                                 const algos::UpdateBenchOptions& opt) {
  const AlgoEntry& entry = find_algo(algo);
  auto config = entry.make_config();
  for (const auto& kv : sets) config->params().set_assignment(kv);
  return algos::bench_update([&](const Space& obs, const Space& act) { return entry.make(*config, obs, act, 1); },
                             opt);
}

}  // namespace rlrepro
