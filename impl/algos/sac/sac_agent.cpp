#include "algos/sac/sac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/replay_agent.hpp"
#include "algos/sac/sac_core.hpp"
#include "core/error.hpp"
#include "replay/per_weights.hpp"

namespace rlrepro::algos {

namespace {

replay::PerConfig per_config(const SacSettings& s) {
  replay::PerConfig pc;
  pc.alpha = s.per_alpha;
  pc.beta0 = s.per_beta0;
  pc.beta_increment = s.per_beta_increment;
  pc.beta_max = s.per_beta_max;
  pc.epsilon = s.per_epsilon;
  return pc;
}

// SAC on the common shell: uniform replay, or prioritized replay (the course project's eqs. 23-25)
// fed with the core's per-sample TD errors.
struct SacTraits {
  using Settings = SacSettings;
  using Core = SacCore<float>;
  using Batch = SacBatch<float>;
  using Stats = SacUpdateStats;
  using Pass = SquashedGaussianPolicy<float>::Pass;
  static constexpr const char* name = "sac";
  static constexpr const char* label = "SAC";
  static constexpr const char* archive_prefix = "agent.sac.";

  static std::unique_ptr<replay::ReplayMemory> make_replay(const Settings& s, int obs_dim, int act_dim) {
    const size_t capacity = static_cast<size_t>(s.buffer_size);
    if (!s.per) return replay::make_uniform_memory(obs_dim, act_dim, capacity);
    try {
      return replay::make_prioritized_memory(obs_dim, act_dim, capacity, per_config(s));
    } catch (const Error& e) {
      fail("sac: a per_* parameter is invalid: ", e.what());
    }
  }

  static Batch batch_view(const replay::ReplayBatch& b, int B) {
    return Batch{b.obs.leftCols(B),    b.action.leftCols(B),     b.next_obs.leftCols(B),
                 b.reward.head(B),     b.terminated.head(B),     b.weight.head(B)};
  }

  static std::span<const double> priorities(const Core& core) { return core.priorities(); }

  static std::vector<std::string> diagnostic_names(const Settings& s) {
    std::vector<std::string> names = {"critic_loss", "actor_loss",    "alpha",       "entropy",
                                      "q_mean",      "td_error_mean", "td_error_max"};
    if (s.auto_alpha) names.push_back("alpha_loss");
    if (s.v1()) names.push_back("value_loss");
    if (s.per) names.push_back("per_beta");
    return names;
  }

  static void add_diagnostics(const Settings& s, const Stats& st, int64_t env_step, Diagnostics& diag) {
    diag.add("critic_loss", st.critic_loss);
    diag.add("actor_loss", st.actor_loss);
    diag.add("alpha", st.alpha);
    diag.add("entropy", st.entropy);
    diag.add("q_mean", st.q_mean);
    diag.add("td_error_mean", st.td_error_mean);
    diag.add("td_error_max", st.td_error_max);
    if (s.auto_alpha) diag.add("alpha_loss", st.alpha_loss);
    if (s.v1()) diag.add("value_loss", st.value_loss);
    if (s.per) diag.add("per_beta", replay::per_beta(env_step, per_config(s)));
  }

  template <typename Column>
  static void to_env(const ActionScaling& scaling, const Column& unit_action, Vec& action) {
    scaling.to_env(unit_action, action);
  }
};

}  // namespace

std::unique_ptr<Agent> make_sac_agent(const SacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<ReplayAgent<SacTraits>>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_sac_algos(std::vector<AlgoEntry>& registry) {
  using algos::SacConfig;
  using algos::SacSettings;
  const auto add = [&](std::string name, std::string description, SacSettings defaults) {
    registry.push_back(algo_entry<SacConfig>(std::move(name), std::move(description), defaults, algos::make_sac_agent));
  };
  add("sac", "SAC v2: twin Q, target Q, automatic temperature (defaults: Haarnoja et al. 2018b and softlearning)",
      SacSettings{});
  SacSettings v1;
  v1.variant = algos::SacVariant::V1;
  v1.auto_alpha = false;
  add("sac-v1", "SAC v1: V and target V, twin Q, fixed alpha 0.2 (Haarnoja et al. 2018a; EAC replication eqs. 4-6)", v1);
  SacSettings per;
  per.per = true;
  add("sac-per", "SAC v2 with prioritized replay (Schaul et al. 2016 proportional: alpha 0.6, beta from 0.4 to 1; here + 0.001 per env step)", per);
}

}  // namespace rlrepro
