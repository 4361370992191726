#pragma once
// EAC as an Agent of the training loop: float32 networks (EacCore<float>), uniform replay, actions
// in the env's box through ActionScaling. Registered as "eac"; every key is settable with --set.
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/algo_entry.hpp"
#include "algos/eac/eac_settings.hpp"

namespace rlrepro::algos {

struct EacConfig : AgentConfig {
  EacSettings settings;
  ParamSet ps;
  explicit EacConfig(const std::string& name, EacSettings defaults = {}) : settings(std::move(defaults)), ps(name) {
    settings.bind(ps);
  }
  EacConfig(const EacConfig&) = delete;
  ParamSet& params() override { return ps; }
};

std::unique_ptr<Agent> make_eac_agent(const EacSettings& settings, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro::algos

namespace rlrepro {
void register_eac_algos(std::vector<AlgoEntry>& registry);
}  // namespace rlrepro
