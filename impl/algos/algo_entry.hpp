#pragma once
// How an algorithm makes itself known to `rlrepro train --algo NAME` and to the replication grids.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"

namespace rlrepro {

struct AlgoEntry {
  std::string name;
  std::string description;  // one line, with the source of its defaults
  std::function<std::unique_ptr<AgentConfig>()> make_config;
  // seed: the agent's own stream (network init, sampling, replay); it keeps its generator itself.
  std::function<std::unique_ptr<Agent>(AgentConfig& config, const Space& obs, const Space& act, uint64_t seed)> make;
};

// The entry of one named preset: Config is the family's AgentConfig, built from (name, defaults) and
// holding `settings`; make_agent(settings, obs, act, seed) builds the agent.
template <typename Config, typename Settings, typename MakeAgent>
AlgoEntry algo_entry(std::string name, std::string description, Settings defaults, MakeAgent make_agent) {
  AlgoEntry e;
  e.name = name;
  e.description = std::move(description);
  e.make_config = [name, defaults] { return std::make_unique<Config>(name, defaults); };
  e.make = [name, make_agent](AgentConfig& config, const Space& obs, const Space& act, uint64_t seed) {
    auto* c = dynamic_cast<Config*>(&config);
    if (!c) fail(name, ": configuration of another algorithm");
    return make_agent(c->settings, obs, act, seed);
  };
  return e;
}

// impl/algos/register.cpp: one line per algorithm family.
void register_algos(std::vector<AlgoEntry>& registry);

}  // namespace rlrepro
