#include "algos/ppo/ppo_settings.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

void PpoSettings::bind(ParamSet& ps) {
  ps.add("hidden", &hidden, "hidden sizes of the policy and of the value MLP (Schulman et al. 2017 Sec. 6.1, SB3: 64,64)");
  ps.add("activation", &activation, "hidden activation, tanh or relu (Schulman et al. 2017 Sec. 6.1, SB3: tanh)");
  ps.add("init", &init, "orthogonal (Baselines/SB3 gains sqrt2, 0.01, 1) or pytorch (nn.Linear default)");
  ps.add("log_std_init", &log_std_init, "initial state-independent log-std (Baselines ppo2, SB3: 0)");
  ps.add("n_steps", &n_steps, "env steps per rollout before each update (Schulman et al. 2017 Table 3, SB3: 2048)");
  ps.add("n_epochs", &n_epochs, "passes over the rollout per update (Schulman et al. 2017 Table 3, SB3: 10)");
  ps.add("batch_size", &batch_size, "minibatch size (Schulman et al. 2017 Table 3, SB3: 64)");
  ps.add("lr", &lr, "Adam learning rate, constant (Schulman et al. 2017 Table 3, SB3: 3e-4; Baselines anneals it to 0)");
  ps.add("adam_eps", &adam_eps, "Adam epsilon (SB3 ActorCriticPolicy: 1e-5; torch default 1e-8)");
  ps.add("gamma", &gamma, "discount (Schulman et al. 2017 Table 3, SB3: 0.99)");
  ps.add("gae_lambda", &gae_lambda, "GAE lambda (Schulman et al. 2017 Table 3, SB3: 0.95)");
  ps.add("clip_range", &clip_range, "surrogate clipping epsilon (Schulman et al. 2017 Sec. 6.2, SB3: 0.2)");
  ps.add("clip_range_vf", &clip_range_vf, "value clipping around the old value; 0 = off (SB3 default: off)");
  ps.add("ent_coef", &ent_coef, "entropy bonus coefficient (Schulman et al. 2017 Sec. 6.1, SB3: 0)");
  ps.add("vf_coef", &vf_coef, "value-loss coefficient in the joint loss (Baselines ppo2, SB3: 0.5; 1 with separate networks = a separate MSE loss)");
  ps.add("max_grad_norm", &max_grad_norm, "global gradient-norm clip over all parameters; 0 = off (SB3: 0.5)");
  ps.add("normalize_advantage", &normalize_advantage, "per-minibatch advantage normalisation (SB3: true)");
  // Added after the papers' runs were archived; false (the mean action) is what they computed.
  ps.add_later("eval_sample", &eval_sample,
               "evaluation episodes sample actions from the policy (nnabla-rl's PPO) instead of taking its mean "
               "(SB3's deterministic evaluation, the default); own random stream, checkpointed",
               false);
  ps.add("normalize_obs", &normalize_obs, "running mean/var observation normalisation (Zoo/Baselines MuJoCo: true)");
  ps.add("normalize_reward", &normalize_reward, "reward / std of the running discounted return (Zoo/Baselines MuJoCo: true)");
  ps.add("clip_obs", &clip_obs, "normalised observations clipped to +-this (VecNormalize: 10)");
  ps.add("clip_reward", &clip_reward, "normalised rewards clipped to +-this (VecNormalize: 10)");
  ps.add("norm_epsilon", &norm_epsilon, "epsilon in sqrt(var + eps) of the normalisers (VecNormalize: 1e-8)");
}

void PpoSettings::validate() const {
  const auto bad = [](const char* key, const auto& value, const char* need) {
    fail("ppo: parameter '", key, "' = ", value, " is invalid; need ", need);
  };
  if (hidden.empty()) bad("hidden", "[]", "at least one hidden layer");
  for (int h : hidden)
    if (h <= 0) bad("hidden", h, "positive layer sizes");
  if (activation != "tanh" && activation != "relu") bad("activation", activation, "tanh or relu");
  if (init != "orthogonal" && init != "pytorch") bad("init", init, "orthogonal or pytorch");
  if (!std::isfinite(log_std_init)) bad("log_std_init", log_std_init, "a finite number");
  if (n_steps < 2) bad("n_steps", n_steps, ">= 2");
  if (n_epochs < 1) bad("n_epochs", n_epochs, ">= 1");
  if (batch_size < 1 || batch_size > n_steps) bad("batch_size", batch_size, "a value in [1, n_steps]");
  if (!(lr >= 0) || !std::isfinite(lr)) bad("lr", lr, ">= 0");
  if (!(adam_eps > 0) || !std::isfinite(adam_eps)) bad("adam_eps", adam_eps, "> 0");
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma", gamma, "a value in [0, 1]");
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) bad("gae_lambda", gae_lambda, "a value in [0, 1]");
  if (!(clip_range > 0) || !std::isfinite(clip_range)) bad("clip_range", clip_range, "> 0");
  if (!(clip_range_vf >= 0) || !std::isfinite(clip_range_vf)) bad("clip_range_vf", clip_range_vf, ">= 0 (0 = off)");
  if (!std::isfinite(ent_coef)) bad("ent_coef", ent_coef, "a finite number");
  if (!(vf_coef >= 0) || !std::isfinite(vf_coef)) bad("vf_coef", vf_coef, ">= 0");
  if (!(max_grad_norm >= 0) || !std::isfinite(max_grad_norm)) bad("max_grad_norm", max_grad_norm, ">= 0 (0 = off)");
  if (!(clip_obs > 0)) bad("clip_obs", clip_obs, "> 0");
  if (!(clip_reward > 0)) bad("clip_reward", clip_reward, "> 0");
  if (!(norm_epsilon > 0)) bad("norm_epsilon", norm_epsilon, "> 0");
}

PpoSettings ppo_sb3_defaults() { return PpoSettings{}; }

}  // namespace rlrepro::algos
