#include "algos/eac/eac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/agent_streams.hpp"
#include "algos/common/gemm_cost.hpp"
#include "algos/eac/eac_core.hpp"
#include "core/error.hpp"
#include "replay/replay_buffer.hpp"

namespace rlrepro::algos {

namespace {

class EacAgent final : public Agent, public HasUpdateCost {
 public:
  EacAgent(const EacSettings& s, const Space& obs_space, const Space& act_space, uint64_t seed)
      : s_(s), scaling_(act_space), obs_dim_(obs_space.flat_dim()), act_dim_(scaling_.dim()),
        streams_(seed),
        core_(s, obs_dim_, act_dim_, s.batch_size, streams_.init), batch_(obs_dim_, act_dim_, s.batch_size),
        replay_(obs_dim_, act_dim_, static_cast<size_t>(s.buffer_size)) {
    if (obs_space.is_discrete()) fail("eac: the observation space is discrete; EAC needs a Box");
    act_pass_ = core_.policy().make_pass(1);
    obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
    names_ = {"critic_loss", "actor_loss", "value_loss", "transition_loss", "inverse_loss", "empowerment",
              "log_pi", "q_mean"};
  }

  void act(const Vec& obs, Vec& action, bool explore) override {
    if (obs.size() != obs_dim_) fail("eac: observation has ", obs.size(), " entries, expected ", obs_dim_);
    obs1_.col(0) = obs.cast<float>();
    if (explore)
      core_.policy().sample(obs1_, streams_.act, act_pass_);
    else
      core_.policy().deterministic(obs1_, act_pass_);
    scaling_.to_env(act_pass_.action.col(0), action);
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
      const EacBatch<float> view{batch_.obs.leftCols(B), batch_.action.leftCols(B), batch_.next_obs.leftCols(B),
                                 batch_.reward.head(B), batch_.terminated.head(B)};
      core_.update(view, streams_.noise, stats_);
      ++streams_.updates;
      int i = 0;
      diag.add(i++, stats_.critic_loss);
      diag.add(i++, stats_.actor_loss);
      diag.add(i++, stats_.value_loss);
      diag.add(i++, stats_.transition_loss);
      diag.add(i++, stats_.inverse_loss);
      diag.add(i++, stats_.empowerment);
      diag.add(i++, stats_.log_pi);
      diag.add(i++, stats_.q_mean);
    }
  }

  int64_t random_start_steps() const override { return s_.start_steps; }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  UpdateCost update_cost() const override { return core_.update_cost(s_.batch_size); }

  void save(ArchiveWriter& w) const override {
    core_.save(w, "agent.eac.");
    replay_.save(w, "agent.replay");
    streams_.save(w);
  }

  void load(const ArchiveReader& r) override {
    core_.load(r, "agent.eac.");
    replay_.load(r, "agent.replay");
    streams_.load(r);
  }

 private:
  EacSettings s_;
  ActionScaling scaling_;
  int obs_dim_, act_dim_;
  AgentStreams streams_;
  EacCore<float> core_;
  replay::ReplayBatch batch_;
  replay::ReplayBuffer replay_;
  SquashedGaussianPolicy<float>::Pass act_pass_;
  nn::Mat<float> obs1_;
  Vec unit_action_;
  EacUpdateStats stats_;
  std::vector<std::string> names_;
};

}  // namespace

std::unique_ptr<Agent> make_eac_agent(const EacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<EacAgent>(settings, obs, act, seed);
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
