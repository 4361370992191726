#include "algos/spac/spac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/agent_streams.hpp"
#include "algos/common/finite.hpp"
#include "algos/common/gemm_cost.hpp"
#include "algos/spac/spac_core.hpp"
#include "core/error.hpp"
#include "replay/replay_buffer.hpp"

namespace rlrepro::algos {

namespace {

class SpacAgent final : public Agent, public HasUpdateCost {
 public:
  SpacAgent(const SpacSettings& s, const Space& obs_space, const Space& act_space, uint64_t seed)
      : s_(s), scaling_(act_space), obs_dim_(obs_space.flat_dim()), act_dim_(scaling_.dim()),
        streams_(seed),
        core_(s, obs_dim_, act_dim_, s.batch_size, streams_.init), batch_(obs_dim_, act_dim_, s.batch_size),
        replay_(obs_dim_, act_dim_, static_cast<size_t>(s.buffer_size)) {
    if (obs_space.is_discrete()) fail("spac: the observation space is discrete; SPAC needs a Box");
    act_pass_ = core_.policy().make_pass(1);
    obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
    names_ = {"critic_loss", "value_loss", "actor_loss", "q_mean", "pi_sq_mean", "tsallis_entropy", "policy_std"};
  }

  void act(const Vec& obs, Vec& action, bool explore) override {
    if (obs.size() != obs_dim_) fail("spac: observation has ", obs.size(), " entries, expected ", obs_dim_);
    obs1_.col(0) = obs.cast<float>();
    if (explore)
      core_.policy().sample(obs1_, streams_.act, act_pass_);
    else
      core_.policy().deterministic(obs1_, act_pass_);
    require_all_finite(act_pass_.action.col(0), "policy action");
    // The unbounded sample is clipped for the env only (see spac_core.hpp); replay keeps the clipped one.
    scaling_.to_env(act_pass_.action.col(0).cwiseMax(-1.0f).cwiseMin(1.0f), action);
  }

  void observe(const Transition& t) override {
    scaling_.to_unit(t.action, unit_action_);
    replay_.add(t.obs, unit_action_, t.reward, t.next_obs, t.terminated);
  }

  void update(int64_t env_step, Diagnostics& diag) override {
    if (env_step < s_.first_update_step() || replay_.size() < static_cast<size_t>(s_.batch_size)) return;
    const int B = s_.batch_size;
    for (int k = 0; k < s_.updates_per_step; ++k) {
      replay_.sample(B, streams_.replay, batch_);
      const SpacBatch<float> view{batch_.obs.leftCols(B), batch_.action.leftCols(B), batch_.next_obs.leftCols(B),
                                  batch_.reward.head(B), batch_.terminated.head(B)};
      core_.update(view, streams_.noise, stats_);
      ++streams_.updates;
      int i = 0;
      diag.add(i++, stats_.critic_loss);
      diag.add(i++, stats_.value_loss);
      diag.add(i++, stats_.actor_loss);
      diag.add(i++, stats_.q_mean);
      diag.add(i++, stats_.pi_sq_mean);
      diag.add(i++, stats_.tsallis);
      diag.add(i++, stats_.policy_std);
    }
  }

  int64_t random_start_steps() const override { return s_.start_steps; }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  UpdateCost update_cost() const override { return core_.update_cost(s_.batch_size); }

  void save(ArchiveWriter& w) const override {
    core_.save(w, "agent.spac.");
    replay_.save(w, "agent.replay");
    streams_.save(w);
  }

  void load(const ArchiveReader& r) override {
    core_.load(r, "agent.spac.");
    replay_.load(r, "agent.replay");
    streams_.load(r);
  }

 private:
  SpacSettings s_;
  ActionScaling scaling_;
  int obs_dim_, act_dim_;
  AgentStreams streams_;
  SpacCore<float> core_;
  replay::ReplayBatch batch_;
  replay::ReplayBuffer replay_;
  SpacPolicy<float>::Pass act_pass_;
  nn::Mat<float> obs1_;
  Vec unit_action_;
  SpacUpdateStats stats_;
  std::vector<std::string> names_;
};

}  // namespace

std::unique_ptr<Agent> make_spac_agent(const SpacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<SpacAgent>(settings, obs, act, seed);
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
  mixture.policy = "mixture";
  mixture.components = 4;
  mixture.hidden = {100, 100};
  add("spac-mixture", "SPAC with a mixture of 4 Gaussians and 100-100 networks (paper Sec. IV-C, V-A: multi-goal)",
      mixture);
}

}  // namespace rlrepro
