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

// impl/algos/register.cpp: one line per algorithm family.
void register_algos(std::vector<AlgoEntry>& registry);

}  // namespace rlrepro
