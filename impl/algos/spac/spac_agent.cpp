#include "algos/spac/spac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/finite.hpp"
#include "algos/common/replay_agent.hpp"
#include "algos/spac/spac_core.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

namespace {

struct SpacTraits : UniformReplayTraits<SpacBatch<float>, SpacCore<float>> {
  using Settings = SpacSettings;
  using Core = SpacCore<float>;
  using Batch = SpacBatch<float>;
  using Stats = SpacUpdateStats;
  using Pass = SpacPolicy<float>::Pass;
  static constexpr const char* name = "spac";
  static constexpr const char* label = "SPAC";
  static constexpr const char* archive_prefix = "agent.spac.";

  static std::vector<std::string> diagnostic_names(const Settings&) {
    return {"critic_loss", "value_loss", "actor_loss", "q_mean", "pi_sq_mean", "tsallis_entropy", "policy_std"};
  }

  static void add_diagnostics(const Settings&, const Stats& stats, int64_t /*env_step*/, Diagnostics& diag) {
    diag.add("critic_loss", stats.critic_loss);
    diag.add("value_loss", stats.value_loss);
    diag.add("actor_loss", stats.actor_loss);
    diag.add("q_mean", stats.q_mean);
    diag.add("pi_sq_mean", stats.pi_sq_mean);
    diag.add("tsallis_entropy", stats.tsallis);
    diag.add("policy_std", stats.policy_std);
  }

  template <typename Column>
  static void to_env(const ActionScaling& scaling, const Column& unit_action, Vec& action) {
    require_all_finite(unit_action, "policy action");
    // The unbounded sample is clipped for the env only (see spac_core.hpp); replay keeps the clipped one.
    scaling.to_env(unit_action.cwiseMax(-1.0f).cwiseMin(1.0f), action);
  }
};

}  // namespace

std::unique_ptr<Agent> make_spac_agent(const SpacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<ReplayAgent<SpacTraits>>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_spac_algos(std::vector<AlgoEntry>& registry) {
  using algos::SpacConfig;
  using algos::SpacSettings;
  const auto add = [&](std::string name, std::string description, SpacSettings defaults) {
    registry.push_back(algo_entry<SpacConfig>(std::move(name), std::move(description), defaults, algos::make_spac_agent));
  };
  add("spac", "SPAC: sparse Tsallis actor-critic, V + target V + Q, diagonal Gaussian policy (SAC defaults, alpha 0.2)",
      SpacSettings{});
  SpacSettings mixture;
  mixture.policy = algos::SpacPolicyKind::Mixture;
  mixture.components = 4;
  mixture.hidden = {100, 100};
  add("spac-mixture", "SPAC with a mixture of 4 Gaussians and 100-100 networks (paper Sec. IV-C, V-A: multi-goal)",
      mixture);
}

}  // namespace rlrepro
