#include "algos/ddpg_td3/deterministic_agent.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rlrepro::algos {

DeterministicAgent::DeterministicAgent(const std::string& name, const DeterministicSettings& s,
                                       const Space& obs_space, const Space& act_space, uint64_t seed)
    : name_(name), s_(s), scaling_(act_space), obs_dim_(obs_space.flat_dim()), act_dim_(scaling_.dim()),
      init_rng_(seed, 1), act_rng_(seed, 2), replay_rng_(seed, 3), noise_rng_(seed, 4),
      core_(s, obs_dim_, act_dim_, s.batch_size, init_rng_, name),
      replay_(obs_dim_, act_dim_, static_cast<size_t>(s.buffer_size)), batch_(obs_dim_, act_dim_, s.batch_size) {
  if (obs_space.is_discrete()) fail(name_, ": the observation space is discrete; ", name_, " needs a Box");
  if (s_.exploration == Exploration::Ou) ou_ = OrnsteinUhlenbeckNoise(act_dim_, s_.ou_theta, s_.ou_sigma, s_.ou_dt);
  act_ws_ = core_.actor().make_workspace(1);
  obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
  unit1_ = nn::Mat<float>::Zero(act_dim_, 1);
  explore_action_ = Vec::Zero(act_dim_);
  names_ = {"critic_loss", "actor_loss", "q_mean", "td_error_mean", "td_error_max"};
}

void DeterministicAgent::act(const Vec& obs, Vec& action, bool explore) {
  if (obs.size() != obs_dim_) fail(name_, ": observation has ", obs.size(), " entries, expected ", obs_dim_);
  obs1_.col(0) = obs.cast<float>();
  unit1_ = core_.actor().forward(obs1_, act_ws_);
  if (explore) {
    // Noise and clipping in double, on the float action (sfujim: numpy float64 noise on the
    // float32 actor output, then .clip(-max_action, max_action)).
    explore_action_ = unit1_.col(0).cast<double>();
    if (s_.exploration == Exploration::Ou) {
      explore_action_ += ou_.sample(act_rng_);
    } else {
      for (int i = 0; i < act_dim_; ++i) explore_action_[i] += s_.exploration_noise * act_rng_.normal();
    }
    for (int i = 0; i < act_dim_; ++i) explore_action_[i] = std::clamp(explore_action_[i], -1.0, 1.0);
    scaling_.to_env(explore_action_, action);
  } else {
    scaling_.to_env(unit1_.col(0), action);
  }
}

void DeterministicAgent::observe(const Transition& t) {
  scaling_.to_unit(t.action, unit_action_);
  replay_.add(t.obs, unit_action_, t.reward, t.next_obs, t.terminated);
  if ((t.terminated || t.truncated) && s_.exploration == Exploration::Ou) ou_.reset();
}

void DeterministicAgent::update(int64_t env_step, Diagnostics& diag) {
  const int B = s_.batch_size;
  if (env_step <= s_.last_step_without_update() || replay_.size() < static_cast<size_t>(B)) return;
  for (int k = 0; k < s_.updates_per_step; ++k) {
    replay_.sample(B, replay_rng_, batch_);
    const DeterministicBatch<float> view{batch_.obs.leftCols(B), batch_.action.leftCols(B),
                                         batch_.next_obs.leftCols(B), batch_.reward.head(B),
                                         batch_.terminated.head(B)};
    core_.update(view, noise_rng_, stats_);
    ++updates_;
    diag.add("critic_loss", stats_.critic_loss);
    if (stats_.actor_updated) diag.add("actor_loss", stats_.actor_loss);
    diag.add("q_mean", stats_.q_mean);
    diag.add("td_error_mean", stats_.td_error_mean);
    diag.add("td_error_max", stats_.td_error_max);
  }
}

void DeterministicAgent::save(ArchiveWriter& w) const {
  core_.save(w, "agent.det.");
  replay_.save(w, "agent.replay");
  if (s_.exploration == Exploration::Ou) ou_.save(w, "agent.ou");
  put_rng_state(w, "agent.rng.init", init_rng_.state());
  put_rng_state(w, "agent.rng.act", act_rng_.state());
  put_rng_state(w, "agent.rng.replay", replay_rng_.state());
  put_rng_state(w, "agent.rng.noise", noise_rng_.state());
  w.put_i64("agent.updates", updates_);
}

void DeterministicAgent::load(const ArchiveReader& r) {
  core_.load(r, "agent.det.");
  replay_.load(r, "agent.replay");
  if (s_.exploration == Exploration::Ou) ou_.load(r, "agent.ou");
  init_rng_.set_state(get_rng_state(r, "agent.rng.init"));
  act_rng_.set_state(get_rng_state(r, "agent.rng.act"));
  replay_rng_.set_state(get_rng_state(r, "agent.rng.replay"));
  noise_rng_.set_state(get_rng_state(r, "agent.rng.noise"));
  updates_ = r.get_i64("agent.updates");
}

std::unique_ptr<Agent> make_deterministic_agent(const std::string& name, const DeterministicSettings& settings,
                                                const Space& obs, const Space& act, uint64_t seed) {
  settings.validate(name);
  return std::make_unique<DeterministicAgent>(name, settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_deterministic_algos(std::vector<AlgoEntry>& registry) {
  using algos::DeterministicConfig;
  using algos::DeterministicSettings;
  const auto add = [&](std::string name, std::string description, DeterministicSettings defaults) {
    AlgoEntry e;
    e.name = name;
    e.description = std::move(description);
    e.make_config = [name, defaults] { return std::make_unique<DeterministicConfig>(name, defaults); };
    e.make = [name](AgentConfig& config, const Space& obs, const Space& act, uint64_t seed) {
      auto* c = dynamic_cast<DeterministicConfig*>(&config);
      if (!c) fail(name, ": configuration of another algorithm");
      return algos::make_deterministic_agent(name, c->settings, obs, act, seed);
    };
    registry.push_back(std::move(e));
  };
  add("td3", "TD3: clipped double Q, target smoothing 0.2/0.5, policy delay 2 (defaults: sfujim/TD3 TD3.py, main.py)",
      DeterministicSettings::td3());
  add("ddpg", "DDPG as re-tuned by the TD3 authors, 256-256, lr 3e-4, tau 0.005 (sfujim/TD3 OurDDPG.py, main.py)",
      DeterministicSettings::our_ddpg());
  add("ddpg-original",
      "DDPG of Lillicrap et al. 2016: 400-300, lr 1e-4/1e-3, critic L2 1e-2, tau 1e-3, batch 64, OU noise",
      DeterministicSettings::original_ddpg());
}

}  // namespace rlrepro
