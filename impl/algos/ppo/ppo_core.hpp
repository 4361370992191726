#pragma once
// The PPO networks and the loss of one minibatch, templated on the scalar so the tests can check the
// gradient in double. Policy: an MLP obs -> mean (Box, with one state-independent log-std parameter
// per action dimension) or obs -> logits (Discrete). Value: a separate MLP obs -> V. The loss is
// Stable-Baselines3's (ppo.py), which for settings with a separate MSE critic loss (vf_coef 1)
// and no gradient clipping is the same update because Adam acts element by element:
//   A     = (A - mean A) / (std A + 1e-8)       per minibatch, unbiased std, when normalize_advantage
//   r     = exp(log pi(a|s) - log pi_old(a|s))
//   L_pi  = -mean min(r A, clip(r, 1-eps, 1+eps) A)
//   V'    = V_old + clip(V - V_old, -eps_vf, eps_vf)  when clip_range_vf > 0, else V
//   L_V   = mean (R - V')^2                     (torch's F.mse_loss: no 1/2)
//   L_H   = -mean H(pi(.|s))
//   L     = L_pi + ent_coef L_H + vf_coef L_V
// then one global gradient-norm clip over all parameters (max_grad_norm) and Adam on each parameter
// vector (policy MLP, log-std, value MLP) with shared hyperparameters; with one shared step count
// this equals SB3's single Adam over all parameters.
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "algos/ppo/ppo_settings.hpp"
#include "core/archive.hpp"
#include "core/rng.hpp"
#include "distributions/categorical.hpp"
#include "distributions/diag_gaussian.hpp"
#include "nn/sequential.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

// One minibatch, batch in columns. actions: act_dim x B (Box) or 1 x B holding action indices
// (Discrete). Rows of one value per sample: 1 x B.
template <typename T>
struct PpoMinibatch {
  nn::ConstMatRef<T> obs, actions;
  nn::ConstWeightsRef<T> old_logp, advantages, returns, old_values;
};

struct PpoLossStats {
  double loss = 0, policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

template <typename T>
class PpoCore {
 public:
  // action_count > 0: Discrete(action_count), else Box of action_dim.
  PpoCore(const PpoSettings& settings, int obs_dim, int action_dim, int action_count, int max_batch, Rng& init_rng);

  bool discrete() const { return action_count_ > 0; }
  int obs_dim() const { return obs_dim_; }
  int action_rows() const { return discrete() ? 1 : action_dim_; }  // rows of a stored action
  const PpoSettings& settings() const { return s_; }

  // Acting on one observation (obs_dim x 1). Samples from the policy (Box: eps drawn with
  // rng.normal() per dimension; Discrete: one rng.uniform()) and writes the action (unclipped; a
  // Discrete index as T), its log-probability and V(obs).
  void sample(const nn::ConstMatRef<T>& obs, Rng& rng, Eigen::Ref<nn::Vec<T>> action, T& logp, T& value);
  // The mean (Box) or the most probable action (Discrete).
  void deterministic(const nn::ConstMatRef<T>& obs, Eigen::Ref<nn::Vec<T>> action);
  T value(const nn::ConstMatRef<T>& obs);

  // Zeroes every gradient, then fills them with dL/dtheta of the minibatch loss above; returns L.
  // No allocation.
  T loss_and_gradients(const PpoMinibatch<T>& mb, PpoLossStats& stats);
  // Gradient clipping and one Adam step on every parameter vector; throws DivergenceError when a
  // gradient or a parameter is not finite. Returns the pre-clip gradient norm.
  double apply_gradients();

  nn::Sequential<T>& policy_net() { return pi_; }
  nn::Sequential<T>& value_net() { return v_; }
  nn::Vec<T>& log_std() { return log_std_; }
  nn::Vec<T>& log_std_grad() { return log_std_grad_; }
  const nn::Vec<T>& log_std() const { return log_std_; }

  UpdateCost update_cost(int batch) const;  // the GEMMs of one minibatch step
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  PpoSettings s_;
  int obs_dim_, action_dim_, action_count_, max_batch_;
  nn::Sequential<T> pi_, v_;
  nn::Vec<T> log_std_, log_std_grad_;
  optim::Adam<T> pi_opt_, log_std_opt_, v_opt_;
  typename nn::Sequential<T>::Workspace pi_ws_, v_ws_, pi_act_ws_, v_act_ws_;
  dist::DiagGaussian<T> gauss_;
  dist::Categorical<T> cat_;
  // Minibatch scratch (max_batch columns).
  nn::RowVec<T> logp_, dlogp_, adv_, entropy_, dentropy_, dvalue_;
  nn::Mat<T> dhead_, dhead_entropy_, dlog_std_col_, dlog_std_entropy_col_;
  dist::IndexRow action_index_;
  // Acting scratch (one column).
  nn::Mat<T> eps1_, act1_;
  nn::RowVec<T> logp1_, uniform1_;
  dist::IndexRow index1_;
};

extern template class PpoCore<float>;
extern template class PpoCore<double>;

}  // namespace rlrepro::algos
