#pragma once
// Prioritized experience replay (Schaul et al. 2016) as the D3QN/SAC course project uses it:
//   priority p_i = (|delta_i| + epsilon)^alpha          (epsilon keeps zero TD error sampleable)
//   P(i) = p_i / sum_j p_j                             (the tree stores p_i, already raised to alpha)
//   w_i = (N P(i))^(-beta) / max_j w_j = (p_i / min_j p_j)^(-beta)
//   beta(step) = min(beta_max, beta0 + increment * step)   (0.4, +0.001 per env step, capped at 1.0)
#include <cstdint>
#include <span>

#include "replay/sum_tree.hpp"

namespace rlrepro::replay {

struct PerConfig {
  double alpha = 0.6;  // the paper's beta_1
  double beta0 = 0.4;  // the paper's beta_2 at step 0
  double beta_increment = 0.001;
  double beta_max = 1.0;
  double epsilon = 1e-6;
};

void validate(const PerConfig& config);  // names the offending field

double per_priority(double td_error, const PerConfig& config);
double per_beta(int64_t env_step, const PerConfig& config);

// weights[k] = w of slot indices[k] over the tree's used slots (N = tree.size()).
void importance_weights(const SumTree& tree, std::span<const size_t> indices, double beta, std::span<double> weights);

}  // namespace rlrepro::replay
