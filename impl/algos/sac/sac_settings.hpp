#pragma once
// SAC's hyperparameters. Defaults: the SAC authors' (Haarnoja et al. 2018a, arXiv 1801.01290; 2018b,
// arXiv 1812.05905) and their reference code (github rail-berkeley/softlearning, haarnoja/sac):
// 256-256 ReLU, Adam lr 3e-4, gamma 0.99, batch 256, buffer 1e6, tau 0.005 every update, one batch
// per env step after 10,000 uniformly random steps (softlearning's 10 episodes of a 1000-step task),
// the temperature tuned from 1 towards the target entropy -|A|, log-std clamped to [-20, 2] (the
// 2018 code), and alpha 0.2 when fixed (2018a's reward scale 5). The prioritized-replay exponents
// are Schaul et al. (2016)'s proportional variant (alpha 0.6, beta 0.4 annealed to 1); the anneal
// is a fixed increment per env step (default 0.001), since the authors' "to 1 by the end of
// training" depends on the run's length: set (1 - 0.4) / steps for theirs.
#include <cstdint>
#include <string>
#include <vector>

#include "core/param_set.hpp"

namespace rlrepro::algos {

// v2: twin Q + target Qs (Haarnoja et al. 2018b); v1: V + target V (2018a).
enum class SacVariant { V2, V1 };
// The temperature's loss: eq. 22's alpha * E[-logp - H0] (Alpha), or with log(alpha) in place of
// alpha (LogAlpha: softlearning, SB3).
enum class AlphaLoss { Alpha, LogAlpha };
// Prioritized replay's TD error: each critic against its own target Q (PerCritic, eq. 23 of the
// course project literally) or against the shared minimum target (Min).
enum class PerTdTarget { PerCritic, Min };

struct SacSettings {
  SacVariant variant = SacVariant::V2;
  std::vector<int> hidden = {256, 256};
  bool twin_q = true;                // two Q-functions and their minimum (both generations use it)
  double lr = 3e-4;                  // actor, critics, V
  double alpha_lr = 3e-4;            // log-temperature
  double gamma = 0.99;
  double tau = 0.005;
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int64_t start_steps = 10000;       // uniformly random actions first
  int64_t update_after = -1;         // first update at this env step; -1: start_steps
  int updates_per_step = 1;
  bool auto_alpha = true;            // Haarnoja et al. 2018b, Sec. 5
  double alpha = 0.2;                // the fixed temperature
  double initial_alpha = 1.0;        // start of the tuned temperature (softlearning, SB3)
  double initial_log_alpha_sd = 0.0; // > 0: log of the start drawn from N(log initial_alpha, sd^2) (nnabla-rl: 1)
  double target_entropy_per_dim = -1.0;  // H0 = this * |A| (the -|A| heuristic)
  AlphaLoss alpha_loss = AlphaLoss::Alpha;
  double log_std_min = -20.0;
  double log_std_max = 2.0;
  bool per = false;                  // prioritized replay
  double per_alpha = 0.6;
  double per_beta0 = 0.4;
  double per_beta_increment = 0.001;
  double per_beta_max = 1.0;
  double per_epsilon = 1e-6;
  PerTdTarget per_td_target = PerTdTarget::PerCritic;

  void bind(ParamSet& ps);
  void validate() const;  // names the offending key
  bool v1() const { return variant == SacVariant::V1; }
  int64_t first_update_step() const { return update_after < 0 ? start_steps : update_after; }
};

}  // namespace rlrepro::algos
