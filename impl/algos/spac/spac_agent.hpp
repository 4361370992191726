#pragma once
// SPAC as an Agent of the training loop: float32 networks (SpacCore<float>), uniform replay of
// clipped unit actions, ActionScaling to the env's box. Registered as
//   spac          diagonal Gaussian policy, 256-256 (MuJoCo; the paper's choice)
//   spac-mixture  mixture of 4 Gaussians, 100-100 (the multi-goal worlds, Sec. IV-C and V-A)
// Every key stays settable with --set (policy=gaussian|mixture included); presets change defaults only.
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/algo_entry.hpp"
#include "algos/spac/spac_settings.hpp"

namespace rlrepro::algos {

struct SpacConfig : AgentConfig {
  SpacSettings settings;
  ParamSet ps;
  explicit SpacConfig(const std::string& name, SpacSettings defaults = {}) : settings(std::move(defaults)), ps(name) {
    settings.bind(ps);
  }
  SpacConfig(const SpacConfig&) = delete;
  ParamSet& params() override { return ps; }
};

std::unique_ptr<Agent> make_spac_agent(const SpacSettings& settings, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro::algos

namespace rlrepro {
void register_spac_algos(std::vector<AlgoEntry>& registry);
}  // namespace rlrepro
