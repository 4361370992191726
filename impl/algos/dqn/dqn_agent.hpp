#pragma once
// The DQN family as an Agent of the training loop: float32 Q-networks (DqnCore<float>), uniform
// replay, epsilon-greedy acting, a fixed set of held-out states for the Q-estimate diagnostic.
// Registered names (every key stays settable with --set; a name only picks defaults):
//   dqn, ddqn, dueling, d3qn               Nature DQN's settings (Mnih et al. 2015)
//   dqn-minatar, ddqn-minatar, dueling-minatar, d3qn-minatar   MinAtar's example DQN settings
//   dqn-zoo-cartpole                       RL Baselines3 Zoo's tuned CartPole-v1 DQN
// Per env step: observe() stores the transition (and the first heldout_states observations);
// update(t) runs gradient_steps minibatch updates when t % train_every == 0, t >= learning_starts
// and the replay holds a batch, then copies the target when t % target_update_every == 0 (CleanRL's
// order; Stable-Baselines3 copies before training, which differs only where both periods divide t).
// Evaluation acts with eval_epsilon (Nature: 0.05; 0 is greedy); ties go to the lowest action index.
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/algo_entry.hpp"
#include "algos/common/gemm_cost.hpp"
#include "algos/dqn/dqn_core.hpp"
#include "algos/dqn/dqn_settings.hpp"
#include "algos/dqn/epsilon_schedule.hpp"
#include "replay/replay_buffer.hpp"

namespace rlrepro::algos {

struct DqnConfig : AgentConfig {
  DqnSettings settings;
  ParamSet ps;
  explicit DqnConfig(const std::string& name, DqnSettings defaults = {}) : settings(std::move(defaults)), ps(name) {
    settings.bind(ps);
  }
  DqnConfig(const DqnConfig&) = delete;
  ParamSet& params() override { return ps; }
};

class DqnAgent final : public Agent, public HasUpdateCost {
 public:
  // settings: as configured; the agent runs on settings.scaled().
  DqnAgent(const DqnSettings& settings, const Space& obs_space, const Space& act_space, uint64_t seed);

  void act(const Vec& obs, Vec& action, bool explore) override;
  void observe(const Transition& t) override;
  void update(int64_t env_step, Diagnostics& diag) override;
  int64_t random_start_steps() const override { return s_.random_start_steps; }
  std::vector<std::string> diagnostic_names() const override;
  void evaluation_diagnostics(Diagnostics& diag) override;
  void save(ArchiveWriter& w) const override;
  void load(const ArchiveReader& r) override;
  UpdateCost update_cost() const override;

  // For tests and inspection.
  const DqnSettings& effective_settings() const { return s_; }
  double epsilon() const { return schedule_(observed_); }  // of the next exploring action
  int64_t observed() const { return observed_; }
  int64_t target_syncs() const { return target_syncs_; }
  DqnCore<float>& core() { return core_; }
  const replay::ReplayBuffer& replay() const { return replay_; }
  // Mean over the held-out states of max_a Q_online(s, a); NaN until all are collected.
  double heldout_max_q();

 private:
  DqnSettings s_;
  int obs_dim_, n_actions_;
  Rng init_rng_, act_rng_, eval_rng_, replay_rng_;
  DqnCore<float> core_;
  EpsilonSchedule schedule_;
  replay::ReplayBuffer replay_;
  replay::ReplayBatch batch_;
  QNetwork<float>::Pass act_pass_, heldout_pass_;
  nn::Mat<float> obs1_;
  nn::Mat<float> heldout_;  // obs_dim x heldout_states
  int heldout_count_ = 0;
  int64_t observed_ = 0, target_syncs_ = 0;
  DqnUpdateStats stats_;
};

std::unique_ptr<Agent> make_dqn_agent(const DqnSettings& settings, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro::algos

namespace rlrepro {
void register_dqn_algos(std::vector<AlgoEntry>& registry);
}  // namespace rlrepro
