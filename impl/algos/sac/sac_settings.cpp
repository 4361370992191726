#include "algos/sac/sac_settings.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

void SacSettings::bind(ParamSet& ps) {
  ps.add_choice("variant", &variant, {{SacVariant::V2, "v2"}, {SacVariant::V1, "v1"}},
                "v2 (twin Q, target Q; Haarnoja et al. 2018b) or v1 (V and target V; 2018a)");
  ps.add("hidden", &hidden, "hidden layer sizes of actor, critics and V (Haarnoja et al. 2018a App. D, softlearning: 256,256 ReLU)");
  ps.add("twin_q", &twin_q, "two Q-functions, minimum used in targets and actor loss (both SAC papers)");
  ps.add("lr", &lr, "Adam learning rate of actor, critics and V (softlearning: 3e-4)");
  ps.add("alpha_lr", &alpha_lr, "Adam learning rate of log(alpha) (Haarnoja et al. 2018b: 3e-4)");
  ps.add("gamma", &gamma, "discount (softlearning: 0.99)");
  ps.add("tau", &tau, "Polyak rate of the target networks, every update (softlearning: 0.005)");
  ps.add("batch_size", &batch_size, "minibatch size (softlearning: 256)");
  ps.add("buffer_size", &buffer_size, "replay capacity (haarnoja/sac, softlearning: 1e6)");
  ps.add("start_steps", &start_steps, "uniformly random actions for the first N env steps (softlearning: 10 episodes, 10000 on 1000-step tasks)");
  ps.add("update_after", &update_after, "first update at this env step; -1 = start_steps (softlearning trains after its warm-up)");
  ps.add("updates_per_step", &updates_per_step, "gradient steps per env step (softlearning: 1)");
  ps.add("auto_alpha", &auto_alpha, "tune the temperature (Haarnoja et al. 2018b, Sec. 5) instead of fixing it");
  ps.add("alpha", &alpha, "fixed temperature when auto_alpha is false (Haarnoja et al. 2018a: reward scale 5, i.e. 0.2, on Hopper, HalfCheetah, Walker2d, Ant)");
  ps.add("initial_alpha", &initial_alpha, "initial temperature when tuned (softlearning / SB3: 1.0)");
  // Added after the papers' runs were archived; 0 (the start exactly initial_alpha) is what they computed.
  ps.add_later("initial_log_alpha_sd", &initial_log_alpha_sd,
               "tuned temperature: draw the log of its start from N(log initial_alpha, this^2) once per run, from the "
               "init stream after every network's weights (nnabla-rl's AdjustableTemperature: log alpha ~ N(0, 1) "
               "when no initial value is given); 0 = start at initial_alpha (softlearning, SB3)",
               0.0);
  ps.add("target_entropy_per_dim", &target_entropy_per_dim, "target entropy H0 = this * |A| (Haarnoja 2018b: -1)");
  ps.add_choice("alpha_loss", &alpha_loss, {{AlphaLoss::Alpha, "alpha"}, {AlphaLoss::LogAlpha, "log_alpha"}},
                "alpha (alpha * E[-logp - H0], softlearning since 2020) or log_alpha (log(alpha) in its place: softlearning 2018-2020, SB3)");
  ps.add("log_std_min", &log_std_min, "log-std clamp, lower (Haarnoja's code: -20)");
  ps.add("log_std_max", &log_std_max, "log-std clamp, upper (Haarnoja's code: 2)");
  ps.add("per", &per, "prioritized replay (Schaul et al. 2016, proportional variant)");
  ps.add("per_alpha", &per_alpha, "PER sampling exponent (Schaul et al. 2016 proportional: alpha 0.6)");
  ps.add("per_beta0", &per_beta0, "PER importance-sampling exponent at step 0 (Schaul et al. 2016 proportional: beta 0.4)");
  ps.add("per_beta_increment", &per_beta_increment, "importance exponent increase per env step (default 0.001; Schaul et al. reach 1 at the end of training: (1 - beta0) / steps)");
  ps.add("per_beta_max", &per_beta_max, "importance exponent cap (Schaul et al.: 1)");
  ps.add("per_epsilon", &per_epsilon, "added to |TD error| so no priority is zero (Schaul et al.: small constant)");
  ps.add_choice("per_td_target", &per_td_target, {{PerTdTarget::PerCritic, "per_critic"}, {PerTdTarget::Min, "min"}},
                "per_critic (eq. 23: each critic against its own target Q) or min (against the training target)");
}

void SacSettings::validate() const {
  const auto bad = [](const char* key, const auto& value, const char* need) {
    fail("sac: parameter '", key, "' = ", value, " is invalid; need ", need);
  };
  if (hidden.empty()) bad("hidden", "[]", "at least one hidden layer");
  for (int h : hidden)
    if (h <= 0) bad("hidden", h, "positive layer sizes");
  if (!(lr >= 0) || !std::isfinite(lr)) bad("lr", lr, ">= 0");
  if (!(alpha_lr >= 0) || !std::isfinite(alpha_lr)) bad("alpha_lr", alpha_lr, ">= 0");
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma", gamma, "a value in [0, 1]");
  if (!(tau >= 0 && tau <= 1)) bad("tau", tau, "a value in [0, 1]");
  if (batch_size <= 0) bad("batch_size", batch_size, "> 0");
  if (buffer_size <= 0) bad("buffer_size", buffer_size, "> 0");
  if (start_steps < 0) bad("start_steps", start_steps, ">= 0");
  if (update_after < -1) bad("update_after", update_after, ">= 0, or -1 for start_steps");
  if (updates_per_step < 0) bad("updates_per_step", updates_per_step, ">= 0");
  if (!(alpha >= 0) || !std::isfinite(alpha)) bad("alpha", alpha, ">= 0");
  if (!(initial_alpha > 0) || !std::isfinite(initial_alpha)) bad("initial_alpha", initial_alpha, "> 0");
  if (!(initial_log_alpha_sd >= 0) || !std::isfinite(initial_log_alpha_sd))
    bad("initial_log_alpha_sd", initial_log_alpha_sd, ">= 0 (0 = start at initial_alpha)");
  if (!std::isfinite(target_entropy_per_dim)) bad("target_entropy_per_dim", target_entropy_per_dim, "a finite number");
  if (!(log_std_min < log_std_max)) bad("log_std_min", log_std_min, "a value below log_std_max");
}

}  // namespace rlrepro::algos
