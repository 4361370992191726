#include "train/algo_registry.hpp"

#include "train/random_agent.hpp"

namespace rlrepro {

const std::vector<AlgoEntry>& algo_registry() {
  static const std::vector<AlgoEntry> all = [] {
    std::vector<AlgoEntry> r;
    r.push_back({"random", "uniformly random actions (baseline)", make_random_agent_config, make_random_agent});
    register_algos(r);
    return r;
  }();
  return all;
}

const AlgoEntry& find_algo(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& e : algo_registry()) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  fail("unknown algorithm '", name, "'; known: ", join(names));
}

}  // namespace rlrepro
