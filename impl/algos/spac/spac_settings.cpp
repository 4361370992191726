#include "algos/spac/spac_settings.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

void SpacSettings::bind(ParamSet& ps) {
  ps.add_choice("policy", &policy, {{SpacPolicyKind::Gaussian, "gaussian"}, {SpacPolicyKind::Mixture, "mixture"}},
                "gaussian (diagonal Gaussian, MuJoCo) or mixture (of `components` Gaussians, Sec. IV-C)");
  ps.add("components", &components, "Gaussians in the mixture policy (paper Sec. V-A: 4)");
  ps.add("hidden", &hidden, "hidden layer sizes of actor, Q and V (multi-goal: 100,100 in the paper; else SAC's 256,256)");
  ps.add("lr", &lr, "Adam learning rate of actor, Q and V (SAC default: 3e-4)");
  ps.add("gamma", &gamma, "discount (SAC default: 0.99)");
  ps.add("tau", &tau, "Polyak rate of the target V, every update (SAC default: 0.005)");
  ps.add("alpha", &alpha, "coefficient of the sparse Tsallis entropy W = 1/2 (1 - E_pi[pi]) (SAC's 0.2; paper silent)");
  ps.add_choice("regularizer", &regularizer,
                {{SpacRegularizer::Tsallis, "tsallis"}, {SpacRegularizer::Shannon, "shannon"}},
                "tsallis (SPAC: alpha/2 (1 - E_pi[pi])) or shannon (SAC: -alpha log pi, same policy and update)");
  ps.add_choice("baseline", &baseline,
                {{SpacBaseline::Value, "value"}, {SpacBaseline::Sample, "sample"}, {SpacBaseline::None, "none"}},
                "policy-gradient baseline for E_a Q: value (V(s) - alpha/2 (1 - E_pi[pi])), sample, none");
  ps.add("batch_size", &batch_size, "minibatch size (SAC default: 256)");
  ps.add("buffer_size", &buffer_size, "replay capacity (SAC default: 1e6)");
  ps.add("start_steps", &start_steps, "uniformly random actions for the first N env steps (SAC default: 10000)");
  ps.add("update_after", &update_after, "first update at this env step; -1 = start_steps");
  ps.add("updates_per_step", &updates_per_step, "gradient steps per env step (SAC default: 1)");
  ps.add("log_std_min", &log_std_min, "log-std clamp, lower (SAC's -20)");
  ps.add("log_std_max", &log_std_max, "log-std clamp, upper (SAC's 2)");
}

void SpacSettings::validate() const {
  const auto bad = [](const char* key, const auto& value, const char* need) {
    fail("spac: parameter '", key, "' = ", value, " is invalid; need ", need);
  };
  if (components <= 0) bad("components", components, "> 0");
  if (hidden.empty()) bad("hidden", "[]", "at least one hidden layer");
  for (int h : hidden)
    if (h <= 0) bad("hidden", h, "positive layer sizes");
  if (!(lr >= 0) || !std::isfinite(lr)) bad("lr", lr, ">= 0");
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma", gamma, "a value in [0, 1]");
  if (!(tau >= 0 && tau <= 1)) bad("tau", tau, "a value in [0, 1]");
  if (!(alpha >= 0) || !std::isfinite(alpha)) bad("alpha", alpha, ">= 0");
  if (batch_size <= 0) bad("batch_size", batch_size, "> 0");
  if (buffer_size <= 0) bad("buffer_size", buffer_size, "> 0");
  if (start_steps < 0) bad("start_steps", start_steps, ">= 0");
  if (update_after < -1) bad("update_after", update_after, ">= 0, or -1 for start_steps");
  if (updates_per_step < 0) bad("updates_per_step", updates_per_step, ">= 0");
  if (!(log_std_min < log_std_max)) bad("log_std_min", log_std_min, "a value below log_std_max");
}

}  // namespace rlrepro::algos
