#include "algos/eac/eac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/replay_agent.hpp"
#include "algos/eac/eac_core.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

namespace {

struct EacTraits : UniformReplayTraits<EacBatch<float>, EacCore<float>> {
  using Settings = EacSettings;
  using Core = EacCore<float>;
  using Batch = EacBatch<float>;
  using Stats = EacUpdateStats;
  using Pass = SquashedGaussianPolicy<float>::Pass;
  static constexpr const char* name = "eac";
  static constexpr const char* label = "EAC";
  static constexpr const char* archive_prefix = "agent.eac.";

  static std::vector<std::string> diagnostic_names(const Settings&) {
    return {"critic_loss",  "actor_loss", "value_loss", "transition_loss", "inverse_loss",
            "empowerment", "log_pi",     "q_mean"};
  }

  static void add_diagnostics(const Settings&, const Stats& stats, int64_t /*env_step*/, Diagnostics& diag) {
    diag.add("critic_loss", stats.critic_loss);
    diag.add("actor_loss", stats.actor_loss);
    diag.add("value_loss", stats.value_loss);
    diag.add("transition_loss", stats.transition_loss);
    diag.add("inverse_loss", stats.inverse_loss);
    diag.add("empowerment", stats.empowerment);
    diag.add("log_pi", stats.log_pi);
    diag.add("q_mean", stats.q_mean);
  }

  template <typename Column>
  static void to_env(const ActionScaling& scaling, const Column& unit_action, Vec& action) {
    scaling.to_env(unit_action, action);
  }
};

}  // namespace

std::unique_ptr<Agent> make_eac_agent(const EacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<ReplayAgent<EacTraits>>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_eac_algos(std::vector<AlgoEntry>& registry) {
  AlgoEntry e;
  e.name = "eac";
  e.description =
      "EAC: SAC v1 + Gaussian transition and inverse-dynamics models, empowerment term beta f (Leibfried et al. 2019; "
      "EAC replication eqs. 9-14)";
  e.make_config = [] { return std::make_unique<algos::EacConfig>("eac"); };
  e.make = [](AgentConfig& config, const Space& obs, const Space& act, uint64_t seed) {
    auto* c = dynamic_cast<algos::EacConfig*>(&config);
    if (!c) fail("eac: configuration of another algorithm");
    return algos::make_eac_agent(c->settings, obs, act, seed);
  };
  registry.push_back(std::move(e));
}

}  // namespace rlrepro
