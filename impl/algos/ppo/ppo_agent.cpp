#include "algos/ppo/ppo_agent.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace rlrepro::algos {

namespace {

Eigen::Map<const nn::Mat<float>> as_column(const nn::Vec<float>& v) { return {v.data(), v.size(), 1}; }

// Population variance (numpy's np.var, as SB3's explained_variance uses it) of a - b (b may be null).
double variance(const nn::Vec<float>& a, const nn::Vec<float>* b) {
  const auto at = [&](Eigen::Index i) { return double(a[i]) - (b ? double((*b)[i]) : 0.0); };
  double mean = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) mean += at(i);
  mean /= double(a.size());
  double ss = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) ss += (at(i) - mean) * (at(i) - mean);
  return ss / double(a.size());
}

}  // namespace

PpoAgent::PpoAgent(const PpoSettings& s, const Space& obs_space, const Space& act_space, uint64_t seed)
    : s_(s), act_space_(act_space), obs_dim_(obs_space.flat_dim()), init_rng_(seed, 1), act_rng_(seed, 2),
      shuffle_rng_(seed, 3), eval_rng_(seed, 4),
      core_(s, obs_dim_, act_space.is_discrete() ? 1 : act_space.flat_dim(), act_space.is_discrete() ? act_space.n : 0,
            s.batch_size, init_rng_),
      rollout_(s.n_steps, obs_dim_, core_.action_rows()), obs_rms_(obs_dim_),
      reward_scaler_(s.gamma, s.norm_epsilon, s.clip_reward) {
  if (obs_space.is_discrete()) fail("ppo: the observation space is discrete; PPO here needs a Box of observations");
  pending_obs_ = obs1_ = nn::Vec<float>::Zero(obs_dim_);
  pending_action_ = action1_ = nn::Vec<float>::Zero(core_.action_rows());
  perm_.resize(static_cast<size_t>(s.n_steps));
  mb_obs_ = nn::Mat<float>::Zero(obs_dim_, s.batch_size);
  mb_actions_ = nn::Mat<float>::Zero(core_.action_rows(), s.batch_size);
  mb_logp_ = mb_adv_ = mb_ret_ = mb_val_ = nn::RowVec<float>::Zero(s.batch_size);
  names_ = {"loss", "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "explained_variance",
            "grad_norm"};
  if (!core_.discrete()) names_.push_back("log_std_mean");
}

void PpoAgent::normalized(const Vec& obs, Eigen::Ref<nn::Vec<float>> out) const {
  if (s_.normalize_obs)
    normalize_observation(obs_rms_, s_.norm_epsilon, s_.clip_obs, obs, out);
  else
    for (int i = 0; i < obs_dim_; ++i) out[i] = static_cast<float>(obs[i]);
}

void PpoAgent::act(const Vec& obs, Vec& action, bool explore) {
  if (obs.size() != obs_dim_) fail("ppo: observation has ", obs.size(), " entries, expected ", obs_dim_);
  if (explore && s_.normalize_obs) obs_rms_.update(obs);
  normalized(obs, obs1_);
  if (explore) {
    core_.sample(as_column(obs1_), act_rng_, action1_, pending_logp_, pending_value_);
    pending_obs_ = obs1_;
    pending_action_ = action1_;
    pending_ = true;
  } else if (s_.eval_sample) {
    float logp = 0, value = 0;  // not kept: an evaluation action is never observed
    core_.sample(as_column(obs1_), eval_rng_, action1_, logp, value);
  } else {
    core_.deterministic(as_column(obs1_), action1_);
  }
  if (core_.discrete()) {
    action.resize(1);
    action[0] = action1_[0];
  } else {
    action.resize(action1_.size());
    for (Eigen::Index i = 0; i < action1_.size(); ++i)
      action[i] = std::clamp(static_cast<double>(action1_[i]), act_space_.low[i], act_space_.high[i]);
  }
}

void PpoAgent::observe(const Transition& t) {
  if (!pending_) fail("ppo: observe() without a preceding act(obs, action, explore = true)");
  pending_ = false;
  const bool done = t.terminated || t.truncated;
  const double reward = s_.normalize_reward ? reward_scaler_.scale(t.reward, done) : t.reward;
  float next_value = 0;
  if (t.truncated && !t.terminated) {
    // A time limit is not a terminal state: bootstrap from V of the true final observation.
    normalized(t.next_obs, obs1_);
    next_value = core_.value(as_column(obs1_));
  }
  rollout_.add(pending_obs_, pending_action_, pending_logp_, pending_value_, static_cast<float>(reward), t.terminated,
               t.truncated, next_value);
  if (rollout_.full() && !done) {
    normalized(t.next_obs, obs1_);
    rollout_.set_last_next_value(core_.value(as_column(obs1_)));
  }
}

void PpoAgent::update(int64_t /*env_step*/, Diagnostics& diag) {
  if (!rollout_.full()) return;
  rollout_.finish(static_cast<float>(s_.gamma), static_cast<float>(s_.gae_lambda));
  const int n = rollout_.capacity();
  // 1 - Var[R - V] / Var[R] of the values the rollout was collected with (SB3's explained_variance).
  const double var_returns = variance(rollout_.returns, nullptr);
  const double explained =
      var_returns == 0 ? std::nan("") : 1.0 - variance(rollout_.returns, &rollout_.values) / var_returns;

  PpoLossStats st, sum;
  double grad_norm_sum = 0;
  int minibatches = 0;
  for (int epoch = 0; epoch < s_.n_epochs; ++epoch) {
    std::iota(perm_.begin(), perm_.end(), 0);
    for (int i = n - 1; i > 0; --i)
      std::swap(perm_[i], perm_[shuffle_rng_.uniform_int(static_cast<uint64_t>(i) + 1)]);
    for (int start = 0; start < n; start += s_.batch_size) {
      const int B = std::min(s_.batch_size, n - start);
      for (int k = 0; k < B; ++k) {
        const int j = perm_[start + k];
        mb_obs_.col(k) = rollout_.obs.col(j);
        mb_actions_.col(k) = rollout_.actions.col(j);
        mb_logp_[k] = rollout_.logp[j];
        mb_adv_[k] = rollout_.advantages[j];
        mb_ret_[k] = rollout_.returns[j];
        mb_val_[k] = rollout_.values[j];
      }
      const PpoMinibatch<float> mb{mb_obs_.leftCols(B),    mb_actions_.leftCols(B), mb_logp_.leftCols(B),
                                   mb_adv_.leftCols(B), mb_ret_.leftCols(B),     mb_val_.leftCols(B)};
      core_.loss_and_gradients(mb, st);
      if (!std::isfinite(st.loss)) throw DivergenceError("ppo loss");
      grad_norm_sum += core_.apply_gradients();
      sum.loss += st.loss;
      sum.policy_loss += st.policy_loss;
      sum.value_loss += st.value_loss;
      sum.entropy += st.entropy;
      sum.approx_kl += st.approx_kl;
      sum.clip_fraction += st.clip_fraction;
      ++minibatches;
    }
  }
  rollout_.clear();
  ++updates_;
  const double m = minibatches;
  diag.add("loss", sum.loss / m);
  diag.add("policy_loss", sum.policy_loss / m);
  diag.add("value_loss", sum.value_loss / m);
  diag.add("entropy", sum.entropy / m);
  diag.add("approx_kl", sum.approx_kl / m);
  diag.add("clip_fraction", sum.clip_fraction / m);
  diag.add("explained_variance", explained);
  diag.add("grad_norm", grad_norm_sum / m);
  if (!core_.discrete()) diag.add("log_std_mean", core_.log_std().template cast<double>().mean());
}

void PpoAgent::save(ArchiveWriter& w) const {
  core_.save(w, "agent.ppo.");
  rollout_.save(w, "agent.ppo.rollout");
  obs_rms_.save(w, "agent.ppo.obs_rms");
  reward_scaler_.save(w, "agent.ppo.reward_scaler");
  put_rng_state(w, "agent.rng.init", init_rng_.state());
  put_rng_state(w, "agent.rng.act", act_rng_.state());
  put_rng_state(w, "agent.rng.shuffle", shuffle_rng_.state());
  // Only when used, so a mean-action run's checkpoint holds exactly the keys it always held.
  if (s_.eval_sample) put_rng_state(w, "agent.rng.eval", eval_rng_.state());
  w.put_i64("agent.ppo.pending", pending_ ? 1 : 0);
  w.put_array("agent.ppo.pending_obs", pending_obs_.data(), {static_cast<int64_t>(pending_obs_.size())});
  w.put_array("agent.ppo.pending_action", pending_action_.data(), {static_cast<int64_t>(pending_action_.size())});
  w.put_f64("agent.ppo.pending_logp", pending_logp_);
  w.put_f64("agent.ppo.pending_value", pending_value_);
  w.put_i64("agent.ppo.updates", updates_);
}

void PpoAgent::load(const ArchiveReader& r) {
  core_.load(r, "agent.ppo.");
  rollout_.load(r, "agent.ppo.rollout");
  obs_rms_.load(r, "agent.ppo.obs_rms");
  reward_scaler_.load(r, "agent.ppo.reward_scaler");
  init_rng_.set_state(get_rng_state(r, "agent.rng.init"));
  act_rng_.set_state(get_rng_state(r, "agent.rng.act"));
  shuffle_rng_.set_state(get_rng_state(r, "agent.rng.shuffle"));
  if (s_.eval_sample) eval_rng_.set_state(get_rng_state(r, "agent.rng.eval"));
  pending_ = r.get_i64("agent.ppo.pending") != 0;
  r.get_array("agent.ppo.pending_obs", pending_obs_.data(), {static_cast<int64_t>(pending_obs_.size())});
  r.get_array("agent.ppo.pending_action", pending_action_.data(), {static_cast<int64_t>(pending_action_.size())});
  pending_logp_ = static_cast<float>(r.get_f64("agent.ppo.pending_logp"));
  pending_value_ = static_cast<float>(r.get_f64("agent.ppo.pending_value"));
  updates_ = r.get_i64("agent.ppo.updates");
}

std::unique_ptr<Agent> make_ppo_agent(const PpoSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  settings.validate();
  return std::make_unique<PpoAgent>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_ppo_algos(std::vector<AlgoEntry>& registry) {
  using algos::PpoConfig;
  using algos::PpoSettings;
  const auto add = [&](std::string name, std::string description, PpoSettings defaults) {
    registry.push_back(algo_entry<PpoConfig>(std::move(name), std::move(description), defaults, algos::make_ppo_agent));
  };
  add("ppo",
      "PPO, community MuJoCo defaults (Stable-Baselines3 / OpenAI Baselines: 64-64 tanh, obs+reward normalisation; "
      "the EAC replication's baseline)",
      algos::ppo_sb3_defaults());
}

}  // namespace rlrepro
