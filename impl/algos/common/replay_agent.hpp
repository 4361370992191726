#pragma once
// The Agent shell around a stochastic actor-critic core trained from replay (SAC, SPAC, EAC):
// unit-box actions (ActionScaling), a single-column policy pass for act(), one replay sample and one
// core update per update step, the core's TD errors back to the replay (prioritized replay uses
// them, uniform replay ignores them), the core's statistics into Diagnostics by name, and
// checkpoints of core, replay and streams. What differs between algorithms is a Traits struct:
//   Settings, Core, Batch, Stats, Pass      the algorithm's types (Pass: the policy's forward workspace)
//   name, label, archive_prefix             "spac", "SPAC", "agent.spac."
//   make_replay(settings, obs_dim, act_dim) the ReplayMemory (UniformReplayTraits: uniform)
//   batch_view(replay_batch, B)             the core's Batch over the sampled columns
//   priorities(core)                        TD errors of the last update (UniformReplayTraits: none)
//   diagnostic_names(settings)              the curve.csv columns this agent fills
//   add_diagnostics(settings, stats, env_step, diag)   one update's statistics, by name
//   to_env(scaling, unit_action, action)    the policy's unit action to the env's box (SPAC clips its
//                                           unbounded Gaussian sample here)
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/common/action_scaling.hpp"
#include "algos/common/agent_streams.hpp"
#include "algos/common/gemm_cost.hpp"
#include "core/error.hpp"
#include "replay/replay_memory.hpp"

namespace rlrepro::algos {

// Defaults of a Traits struct whose core learns from uniform replay and whose Batch is
// {obs, action, next_obs, reward, terminated}.
template <class Batch, class Core>
struct UniformReplayTraits {
  template <class Settings>
  static std::unique_ptr<replay::ReplayMemory> make_replay(const Settings& s, int obs_dim, int act_dim) {
    return replay::make_uniform_memory(obs_dim, act_dim, static_cast<size_t>(s.buffer_size));
  }
  static Batch batch_view(const replay::ReplayBatch& b, int B) {
    return Batch{b.obs.leftCols(B), b.action.leftCols(B), b.next_obs.leftCols(B), b.reward.head(B),
                 b.terminated.head(B)};
  }
  static std::span<const double> priorities(const Core&) { return {}; }
};

template <class Traits>
class ReplayAgent final : public Agent, public HasUpdateCost {
 public:
  using Settings = typename Traits::Settings;
  using Core = typename Traits::Core;

  ReplayAgent(const Settings& s, const Space& obs_space, const Space& act_space, uint64_t seed)
      : s_(s), scaling_(act_space), obs_dim_(obs_space.flat_dim()), act_dim_(scaling_.dim()), streams_(seed),
        core_(s, obs_dim_, act_dim_, s.batch_size, streams_.init), batch_(obs_dim_, act_dim_, s.batch_size),
        replay_(Traits::make_replay(s, obs_dim_, act_dim_)), names_(Traits::diagnostic_names(s)) {
    if (obs_space.is_discrete())
      fail(Traits::name, ": the observation space is discrete; ", Traits::label, " needs a Box");
    act_pass_ = core_.policy().make_pass(1);
    obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
  }

  void act(const Vec& obs, Vec& action, bool explore) override {
    if (obs.size() != obs_dim_) fail(Traits::name, ": observation has ", obs.size(), " entries, expected ", obs_dim_);
    obs1_.col(0) = obs.cast<float>();
    if (explore)
      core_.policy().sample(obs1_, streams_.act, act_pass_);
    else
      core_.policy().deterministic(obs1_, act_pass_);
    Traits::to_env(scaling_, act_pass_.action.col(0), action);
  }

  void observe(const Transition& t) override {
    scaling_.to_unit(t.action, unit_action_);
    replay_->add(t.obs, unit_action_, t.reward, t.next_obs, t.terminated);
  }

  void update(int64_t env_step, Diagnostics& diag) override {
    if (env_step < s_.first_update_step() || replay_->size() < static_cast<size_t>(s_.batch_size)) return;
    const int B = s_.batch_size;
    for (int k = 0; k < s_.updates_per_step; ++k) {
      replay_->sample(B, env_step, streams_.replay, batch_);
      core_.update(Traits::batch_view(batch_, B), streams_.noise, stats_);
      // A core without TD errors gives none: uniform replay ignores that, prioritized replay refuses it.
      std::span<const double> td = Traits::priorities(core_);
      if (td.size() > size_t(B)) td = td.first(size_t(B));
      replay_->update_priorities(std::span<const size_t>(batch_.indices.data(), size_t(B)), td);
      ++streams_.updates;
      Traits::add_diagnostics(s_, stats_, env_step, diag);
    }
  }

  int64_t random_start_steps() const override { return s_.start_steps; }
  std::vector<std::string> diagnostic_names() const override { return names_; }
  UpdateCost update_cost() const override { return core_.update_cost(s_.batch_size); }

  void save(ArchiveWriter& w) const override {
    core_.save(w, Traits::archive_prefix);
    replay_->save(w, "agent.replay");
    streams_.save(w);
  }

  void load(const ArchiveReader& r) override {
    core_.load(r, Traits::archive_prefix);
    replay_->load(r, "agent.replay");
    streams_.load(r);
  }

 private:
  Settings s_;
  ActionScaling scaling_;
  int obs_dim_, act_dim_;
  AgentStreams streams_;
  Core core_;
  replay::ReplayBatch batch_;
  std::unique_ptr<replay::ReplayMemory> replay_;
  std::vector<std::string> names_;
  typename Traits::Pass act_pass_;
  nn::Mat<float> obs1_;
  Vec unit_action_;
  typename Traits::Stats stats_;
};

}  // namespace rlrepro::algos
