#include "algos/sac/sac_agent.hpp"

#include "algos/common/action_scaling.hpp"
#include "algos/common/agent_streams.hpp"
#include "algos/common/finite.hpp"
#include "algos/sac/sac_core.hpp"
#include "core/error.hpp"
#include "replay/prioritized_buffer.hpp"
#include "replay/replay_buffer.hpp"

namespace rlrepro::algos {

namespace {

class SacAgent final : public Agent, public HasUpdateCost {
 public:
  SacAgent(const SacSettings& s, const Space& obs_space, const Space& act_space, uint64_t seed)
      : s_(s), scaling_(act_space), obs_dim_(obs_space.flat_dim()), act_dim_(scaling_.dim()),
        streams_(seed), core_(s, obs_dim_, act_dim_, s.batch_size, streams_.init),
        batch_(obs_dim_, act_dim_, s.batch_size) {
    if (obs_space.is_discrete()) fail("sac: the observation space is discrete; SAC needs a Box");
    const size_t capacity = static_cast<size_t>(s.buffer_size);
    if (s.per) {
      replay::PerConfig pc;
      pc.alpha = s.per_alpha;
      pc.beta0 = s.per_beta0;
      pc.beta_increment = s.per_beta_increment;
      pc.beta_max = s.per_beta_max;
      pc.epsilon = s.per_epsilon;
      try {
        per_ = std::make_unique<replay::PrioritizedReplayBuffer>(obs_dim_, act_dim_, capacity, pc);
      } catch (const Error& e) {
        fail("sac: a per_* parameter is invalid: ", e.what());
      }
    } else {
      uniform_ = std::make_unique<replay::ReplayBuffer>(obs_dim_, act_dim_, capacity);
    }
    act_pass_ = core_.policy().make_pass(1);
    obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
    names_ = {"critic_loss", "actor_loss", "alpha", "entropy", "q_mean", "td_error_mean", "td_error_max"};
    if (s.auto_alpha) names_.push_back("alpha_loss");
    if (s.v1()) names_.push_back("value_loss");
    if (s.per) names_.push_back("per_beta");
  }

  void act(const Vec& obs, Vec& action, bool explore) override {
    if (obs.size() != obs_dim_) fail("sac: observation has ", obs.size(), " entries, expected ", obs_dim_);
    obs1_.col(0) = obs.cast<float>();
    if (explore)
      core_.policy().sample(obs1_, streams_.act, act_pass_);
    else
      core_.policy().deterministic(obs1_, act_pass_);
    scaling_.to_env(act_pass_.action.col(0), action);
  }

  void observe(const Transition& t) override {
    scaling_.to_unit(t.action, unit_action_);
    if (per_)
      per_->add(t.obs, unit_action_, t.reward, t.next_obs, t.terminated);
    else
      uniform_->add(t.obs, unit_action_, t.reward, t.next_obs, t.terminated);
  }

  size_t replay_size() const { return per_ ? per_->size() : uniform_->size(); }

  void update(int64_t env_step, Diagnostics& diag) override {
    if (env_step < s_.first_update_step() || replay_size() < static_cast<size_t>(s_.batch_size)) return;
    const int B = s_.batch_size;
    for (int k = 0; k < s_.updates_per_step; ++k) {
      if (per_)
        per_->sample(B, env_step, streams_.replay, batch_);
      else
        uniform_->sample(B, streams_.replay, batch_);
      const SacBatch<float> view{batch_.obs.leftCols(B),    batch_.action.leftCols(B), batch_.next_obs.leftCols(B),
                                 batch_.reward.head(B),     batch_.terminated.head(B), batch_.weight.head(B)};
      core_.update(view, streams_.noise, stats_);
      if (per_)
        per_->update_priorities(std::span<const size_t>(batch_.indices.data(), size_t(B)),
                                std::span<const double>(core_.priorities().data(), size_t(B)));
      ++streams_.updates;
      int i = 0;
      diag.add(i++, stats_.critic_loss);
      diag.add(i++, stats_.actor_loss);
      diag.add(i++, stats_.alpha);
      diag.add(i++, stats_.entropy);
      diag.add(i++, stats_.q_mean);
      diag.add(i++, stats_.td_error_mean);
      diag.add(i++, stats_.td_error_max);
      if (s_.auto_alpha) diag.add(i++, stats_.alpha_loss);
      if (s_.v1()) diag.add(i++, stats_.value_loss);
      if (s_.per) diag.add(i++, replay::per_beta(env_step, per_->config()));
    }
  }

  int64_t random_start_steps() const override { return s_.start_steps; }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  UpdateCost update_cost() const override { return core_.update_cost(s_.batch_size); }

  void save(ArchiveWriter& w) const override {
    core_.save(w, "agent.sac.");
    if (per_)
      per_->save(w, "agent.replay");
    else
      uniform_->save(w, "agent.replay");
    streams_.save(w);
  }

  void load(const ArchiveReader& r) override {
    core_.load(r, "agent.sac.");
    if (per_)
      per_->load(r, "agent.replay");
    else
      uniform_->load(r, "agent.replay");
    streams_.load(r);
  }

 private:
  SacSettings s_;
  ActionScaling scaling_;
  int obs_dim_, act_dim_;
  AgentStreams streams_;
  SacCore<float> core_;
  replay::ReplayBatch batch_;
  std::unique_ptr<replay::ReplayBuffer> uniform_;
  std::unique_ptr<replay::PrioritizedReplayBuffer> per_;
  SquashedGaussianPolicy<float>::Pass act_pass_;
  nn::Mat<float> obs1_;
  Vec unit_action_;
  SacUpdateStats stats_;
  std::vector<std::string> names_;
};

}  // namespace

std::unique_ptr<Agent> make_sac_agent(const SacSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<SacAgent>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_sac_algos(std::vector<AlgoEntry>& registry) {
  using algos::SacConfig;
  using algos::SacSettings;
  const auto add = [&](std::string name, std::string description, SacSettings defaults) {
    registry.push_back(algo_entry<SacConfig>(std::move(name), std::move(description), defaults, algos::make_sac_agent));
  };
  add("sac", "SAC v2: twin Q, target Q, automatic temperature (defaults: D3QN/PPO/SAC course project, Haarnoja 2018b)",
      SacSettings{});
  SacSettings v1;
  v1.variant = algos::SacVariant::V1;
  v1.auto_alpha = false;
  add("sac-v1", "SAC v1: V and target V, twin Q, fixed alpha 0.2 (Haarnoja et al. 2018a; EAC replication eqs. 4-6)", v1);
  SacSettings per;
  per.per = true;
  add("sac-per", "SAC v2 with prioritized replay (course project Sec. 4.2: alpha 0.6, beta 0.4 +0.001/step)", per);
}

}  // namespace rlrepro
