#pragma once
// SAC as an Agent of the training loop: float32 networks (SacCore<float>), uniform or prioritized
// replay, actions in the env's box through ActionScaling. Registered as
//   sac      v2, twin Q, automatic temperature (Haarnoja et al. 2018b)
//   sac-v1   v1 (V + target V), fixed alpha 0.2 (Haarnoja et al. 2018a tunes no temperature)
//   sac-per  v2 with prioritized replay (Schaul et al. 2016, proportional)
// Every key stays settable with --set; the presets only change defaults.
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/algo_entry.hpp"
#include "algos/sac/sac_settings.hpp"

namespace rlrepro::algos {

struct SacConfig : AgentConfig {
  SacSettings settings;
  ParamSet ps;
  explicit SacConfig(const std::string& name, SacSettings defaults = {}) : settings(std::move(defaults)), ps(name) {
    settings.bind(ps);
  }
  SacConfig(const SacConfig&) = delete;
  ParamSet& params() override { return ps; }
};

std::unique_ptr<Agent> make_sac_agent(const SacSettings& settings, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro::algos

namespace rlrepro {
void register_sac_algos(std::vector<AlgoEntry>& registry);
}  // namespace rlrepro
