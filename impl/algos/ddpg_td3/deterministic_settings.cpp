#include "algos/ddpg_td3/deterministic_settings.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

void DeterministicSettings::bind(ParamSet& ps) {
  ps.add("actor_hidden", &actor_hidden, "actor hidden layer sizes, ReLU (TD3/OurDDPG: 256,256; Lillicrap: 400,300)");
  ps.add("critic_hidden", &critic_hidden, "critic hidden layer sizes, ReLU (TD3/OurDDPG: 256,256; Lillicrap: 400,300)");
  ps.add("critic_action_layer", &critic_action_layer,
         "hidden layers the state passes before the action joins (0: concat at input, sfujim; 1: Lillicrap)");
  ps.add("final_layer_init", &final_layer_init,
         "output layers of actor and critic ~ U(-b, b) when > 0 (Lillicrap: 3e-3; 0: PyTorch default)");
  ps.add("actor_lr", &actor_lr, "Adam learning rate of the actor (TD3/OurDDPG: 3e-4; Lillicrap: 1e-4)");
  ps.add("critic_lr", &critic_lr, "Adam learning rate of the critics (TD3/OurDDPG: 3e-4; Lillicrap: 1e-3)");
  ps.add("critic_weight_decay", &critic_weight_decay, "L2 weight decay of the critics' Adam (Lillicrap: 1e-2)");
  ps.add("gamma", &gamma, "discount (all: 0.99)");
  ps.add("tau", &tau, "Polyak rate of the target networks (TD3/OurDDPG: 0.005; Lillicrap: 1e-3)");
  ps.add("batch_size", &batch_size, "minibatch size (TD3/OurDDPG: 256; Lillicrap: 64)");
  ps.add("buffer_size", &buffer_size, "replay capacity (all: 1e6)");
  ps.add("start_steps", &start_steps, "uniformly random actions for the first N env steps (sfujim main.py: 25000)");
  ps.add("update_after", &update_after, "updates once env_step > this; -1 = start_steps (sfujim main.py)");
  ps.add("updates_per_step", &updates_per_step, "gradient steps per env step (all: 1)");
  ps.add("twin_q", &twin_q, "clipped double Q: two critics, min of the targets (TD3)");
  ps.add("policy_delay", &policy_delay, "actor and target updates every N critic updates (TD3: 2; DDPG: 1)");
  ps.add("target_noise", &target_noise, "std of target policy smoothing noise, unit action box (TD3: 0.2; DDPG: 0)");
  ps.add("target_noise_clip", &target_noise_clip, "clip of the smoothing noise (TD3: 0.5)");
  ps.add_choice("exploration", &exploration, {{Exploration::Gaussian, "gaussian"}, {Exploration::Ou, "ou"}},
                "exploration noise: gaussian (TD3, OurDDPG) or ou (Lillicrap)");
  ps.add("exploration_noise", &exploration_noise, "std of the Gaussian exploration noise, unit action box (0.1)");
  ps.add("ou_theta", &ou_theta, "Ornstein-Uhlenbeck mean reversion (Lillicrap: 0.15)");
  ps.add("ou_sigma", &ou_sigma, "Ornstein-Uhlenbeck diffusion (Lillicrap: 0.2)");
  ps.add("ou_dt", &ou_dt, "Ornstein-Uhlenbeck Euler step (rllab's OUStrategy: 1)");
}

void DeterministicSettings::validate(const std::string& owner) const {
  const auto bad = [&](const char* key, const auto& value, const char* need) {
    fail(owner, ": parameter '", key, "' = ", value, " is invalid; need ", need);
  };
  const auto sizes_ok = [&](const char* key, const std::vector<int>& h) {
    if (h.empty()) bad(key, "[]", "at least one hidden layer");
    for (int v : h)
      if (v <= 0) bad(key, v, "positive layer sizes");
  };
  sizes_ok("actor_hidden", actor_hidden);
  sizes_ok("critic_hidden", critic_hidden);
  if (critic_action_layer < 0 || critic_action_layer > int(critic_hidden.size()))
    bad("critic_action_layer", critic_action_layer, "a value in 0..number of critic hidden layers");
  if (!(final_layer_init >= 0) || !std::isfinite(final_layer_init)) bad("final_layer_init", final_layer_init, ">= 0");
  if (!(actor_lr >= 0) || !std::isfinite(actor_lr)) bad("actor_lr", actor_lr, ">= 0");
  if (!(critic_lr >= 0) || !std::isfinite(critic_lr)) bad("critic_lr", critic_lr, ">= 0");
  if (!(critic_weight_decay >= 0) || !std::isfinite(critic_weight_decay))
    bad("critic_weight_decay", critic_weight_decay, ">= 0");
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma", gamma, "a value in [0, 1]");
  if (!(tau >= 0 && tau <= 1)) bad("tau", tau, "a value in [0, 1]");
  if (batch_size <= 0) bad("batch_size", batch_size, "> 0");
  if (buffer_size <= 0) bad("buffer_size", buffer_size, "> 0");
  if (start_steps < 0) bad("start_steps", start_steps, ">= 0");
  if (update_after < -1) bad("update_after", update_after, ">= 0, or -1 for start_steps");
  if (updates_per_step < 0) bad("updates_per_step", updates_per_step, ">= 0");
  if (policy_delay <= 0) bad("policy_delay", policy_delay, ">= 1");
  if (!(target_noise >= 0) || !std::isfinite(target_noise)) bad("target_noise", target_noise, ">= 0");
  if (!(target_noise_clip >= 0) || !std::isfinite(target_noise_clip))
    bad("target_noise_clip", target_noise_clip, ">= 0");
  if (!(exploration_noise >= 0) || !std::isfinite(exploration_noise))
    bad("exploration_noise", exploration_noise, ">= 0");
  if (!(ou_dt > 0) || !std::isfinite(ou_dt)) bad("ou_dt", ou_dt, "> 0");
  if (!(ou_theta > 0) || !(ou_theta * ou_dt < 2)) bad("ou_theta", ou_theta, "0 < ou_theta * ou_dt < 2 (a stable process)");
  if (!(ou_sigma >= 0) || !std::isfinite(ou_sigma)) bad("ou_sigma", ou_sigma, ">= 0");
}

DeterministicSettings DeterministicSettings::td3() { return DeterministicSettings{}; }

DeterministicSettings DeterministicSettings::our_ddpg() {
  DeterministicSettings s;
  s.twin_q = false;
  s.policy_delay = 1;
  s.target_noise = 0.0;
  return s;
}

DeterministicSettings DeterministicSettings::original_ddpg() {
  DeterministicSettings s;
  s.actor_hidden = {400, 300};
  s.critic_hidden = {400, 300};
  s.critic_action_layer = 1;
  s.final_layer_init = 3e-3;
  s.actor_lr = 1e-4;
  s.critic_lr = 1e-3;
  s.critic_weight_decay = 1e-2;
  s.tau = 1e-3;
  s.batch_size = 64;
  s.start_steps = 0;
  s.twin_q = false;
  s.policy_delay = 1;
  s.target_noise = 0.0;
  s.exploration = Exploration::Ou;
  return s;
}

}  // namespace rlrepro::algos
