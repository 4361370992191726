#pragma once
// SPAC's hyperparameters. The paper (Section V) gives only the network shapes: two hidden layers of
// 100 units and a mixture of four Gaussians for the multi-goal worlds (V-A), 256-256 for Torcs (V-C),
// "identical multi-layer perceptrons" for MuJoCo (V-B); everything else is SAC's default where the paper is
// silent (the SAC authors' settings, as in sac_settings.hpp): 256-256 ReLU, Adam lr 3e-4,
// gamma 0.99, batch 256, buffer 1e6, tau 0.005, one update per env step after 10,000 random steps,
// log-std clamped to [-20, 2], and the fixed temperature alpha = 0.2 of SAC (the paper states no
// value of its regularisation coefficient; Fig. 4 sweeps it on Torcs without numbers in our text).
#include <cstdint>
#include <string>
#include <vector>

#include "core/param_set.hpp"

namespace rlrepro::algos {

// Modes, parsed once from their names (ParamSet::add_choice), so the update compares enums.
enum class SpacPolicyKind { Gaussian, Mixture };  // gaussian (MuJoCo, as the paper), mixture (Section IV-C)
enum class SpacRegularizer { Tsallis, Shannon };
enum class SpacBaseline { Value, Sample, None };

struct SpacSettings {
  SpacPolicyKind policy = SpacPolicyKind::Gaussian;
  int components = 4;                // mixture components K (Section V-A: four)
  std::vector<int> hidden = {256, 256};
  double lr = 3e-4;                  // actor, Q and V
  double gamma = 0.99;
  double tau = 0.005;                // Polyak rate of the target V
  double alpha = 0.2;                // regularisation coefficient (of the sparse Tsallis entropy)
  // tsallis: SPAC's sparse Tsallis entropy 1/2 (1 - E_pi[pi]); shannon: SAC's -log pi on the same
  // policy, networks and likelihood-ratio update (SAC v1 as its authors ran the multi-goal example
  // with a Gaussian mixture), so that a comparison differs in the regulariser alone.
  SpacRegularizer regularizer = SpacRegularizer::Tsallis;
  SpacBaseline baseline = SpacBaseline::Value;  // value: b(s) = V(s) - alpha/2 (1 - E_pi[pi]); sample: Q(s, a'),
                                                // a' a second, independent draw; none: b = 0
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int64_t start_steps = 10000;
  int64_t update_after = -1;         // -1: start_steps
  int updates_per_step = 1;
  double log_std_min = -20.0;
  double log_std_max = 2.0;

  void bind(ParamSet& ps);
  void validate() const;  // names the offending key
  bool mixture() const { return policy == SpacPolicyKind::Mixture; }
  bool shannon() const { return regularizer == SpacRegularizer::Shannon; }
  int policy_components() const { return mixture() ? components : 0; }
  int64_t first_update_step() const { return update_after < 0 ? start_steps : update_after; }
};

}  // namespace rlrepro::algos
