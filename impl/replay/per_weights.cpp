#include "replay/per_weights.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlrepro::replay {

void validate(const PerConfig& c) {
  if (!(c.alpha >= 0.0 && std::isfinite(c.alpha))) fail("PER: alpha must be >= 0, got ", c.alpha);
  if (!(c.beta0 >= 0.0 && c.beta0 <= 1.0)) fail("PER: beta0 must lie in [0, 1], got ", c.beta0);
  if (!(c.beta_increment >= 0.0 && std::isfinite(c.beta_increment))) fail("PER: beta_increment must be >= 0, got ", c.beta_increment);
  if (!(c.beta_max >= c.beta0 && c.beta_max <= 1.0)) fail("PER: beta_max must lie in [beta0, 1], got ", c.beta_max);
  if (!(c.epsilon > 0.0 && std::isfinite(c.epsilon))) fail("PER: epsilon must be positive, got ", c.epsilon);
}

double per_priority(double td_error, const PerConfig& c) {
  if (!std::isfinite(td_error)) fail("PER: TD error is not finite (", td_error, ")");
  return std::pow(std::abs(td_error) + c.epsilon, c.alpha);
}

double per_beta(int64_t env_step, const PerConfig& c) {
  if (env_step < 0) fail("PER: env step must be >= 0, got ", env_step);
  return std::min(c.beta_max, c.beta0 + c.beta_increment * double(env_step));
}

void importance_weights(const SumTree& tree, std::span<const size_t> indices, double beta, std::span<double> weights) {
  if (indices.size() != weights.size()) fail("PER: ", indices.size(), " indices but ", weights.size(), " weight slots");
  const double p_min = tree.min_priority();
  if (!(p_min > 0.0) || !std::isfinite(p_min)) fail("PER: smallest priority must be positive, got ", p_min);
  // (N P(i))^-beta / (N P_min)^-beta: N and the total cancel, which also avoids their rounding.
  for (size_t k = 0; k < indices.size(); ++k) {
    const double p = tree.get(indices[k]);
    if (!(p > 0.0)) fail("PER: sampled slot ", indices[k], " has priority ", p);
    weights[k] = std::pow(p / p_min, -beta);
  }
}

}  // namespace rlrepro::replay
