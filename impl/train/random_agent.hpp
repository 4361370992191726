#pragma once
// Uniformly random actions: the floor every learning claim is measured against, and the cheapest
// agent for exercising the training loop end to end.
#include <memory>

#include "algos/agent.hpp"

namespace rlrepro {

std::unique_ptr<AgentConfig> make_random_agent_config();
std::unique_ptr<Agent> make_random_agent(AgentConfig& config, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro
