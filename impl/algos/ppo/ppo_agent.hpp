#pragma once
// PPO as an Agent of the training loop (float32). Per env step: act() normalises the observation
// (updating the running statistics while exploring, as VecNormalize does on every observation it
// returns), samples an action and remembers (obs, action, log p, V); observe() scales the reward,
// evaluates V(true final observation) at a time-limit truncation, and appends the step to the
// rollout; update() runs n_epochs over shuffled minibatches when the rollout is full.
// Box actions are sampled unclipped, stored unclipped (their log p is what the ratio needs) and
// clipped to the env's box before the env sees them (SB3). Registered names: see ppo_settings.hpp.
#include <memory>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "algos/algo_entry.hpp"
#include "algos/common/gemm_cost.hpp"
#include "algos/ppo/ppo_core.hpp"
#include "algos/ppo/ppo_settings.hpp"
#include "algos/ppo/rollout_buffer.hpp"
#include "algos/ppo/running_mean_std.hpp"

namespace rlrepro::algos {

struct PpoConfig : AgentConfig {
  PpoSettings settings;
  ParamSet ps;
  explicit PpoConfig(const std::string& name, PpoSettings defaults) : settings(std::move(defaults)), ps(name) {
    settings.bind(ps);
  }
  PpoConfig(const PpoConfig&) = delete;
  ParamSet& params() override { return ps; }
};

class PpoAgent final : public Agent, public HasUpdateCost {
 public:
  PpoAgent(const PpoSettings& s, const Space& obs_space, const Space& act_space, uint64_t seed);

  void act(const Vec& obs, Vec& action, bool explore) override;
  void observe(const Transition& t) override;
  void update(int64_t env_step, Diagnostics& diag) override;
  std::vector<std::string> diagnostic_names() const override { return names_; }
  UpdateCost update_cost() const override { return core_.update_cost(s_.batch_size); }
  void save(ArchiveWriter& w) const override;
  void load(const ArchiveReader& r) override;

  // For tests: the networks, the rollout of the current (or, right after an update, the last)
  // iteration, the normalisers, and the observation as the networks see it.
  PpoCore<float>& core() { return core_; }
  const RolloutBuffer<float>& rollout() const { return rollout_; }
  const RunningMeanStd& obs_stats() const { return obs_rms_; }
  void normalized(const Vec& obs, Eigen::Ref<nn::Vec<float>> out) const;
  int64_t updates() const { return updates_; }

 private:
  PpoSettings s_;
  Space act_space_;
  int obs_dim_;
  Rng init_rng_, act_rng_, shuffle_rng_;
  Rng eval_rng_;  // eval_sample's draws only, so training's streams are those of a mean-action run
  PpoCore<float> core_;
  RolloutBuffer<float> rollout_;
  RunningMeanStd obs_rms_;
  RewardScaler reward_scaler_;
  // What act(explore) chose, waiting for observe().
  bool pending_ = false;
  nn::Vec<float> pending_obs_, pending_action_;
  float pending_logp_ = 0, pending_value_ = 0;
  nn::Vec<float> obs1_, action1_;
  // Minibatch scratch.
  std::vector<int> perm_;
  nn::Mat<float> mb_obs_, mb_actions_;
  nn::RowVec<float> mb_logp_, mb_adv_, mb_ret_, mb_val_;
  std::vector<std::string> names_;
  int64_t updates_ = 0;
};

std::unique_ptr<Agent> make_ppo_agent(const PpoSettings& settings, const Space& obs, const Space& act, uint64_t seed);

}  // namespace rlrepro::algos

namespace rlrepro {
void register_ppo_algos(std::vector<AlgoEntry>& registry);
}  // namespace rlrepro
