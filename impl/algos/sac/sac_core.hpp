#pragma once
// The SAC update on a minibatch, templated on the scalar so the tests can check every loss and
// gradient in double. Both generations:
//
// v2 (Haarnoja et al. 2018b; the course project's Algorithm 1, eqs. 17, 21, 22):
//   y      = r + gamma (1 - terminated) (min_l Qbar_l(s', a') - alpha log pi(a'|s')),  a' ~ pi(.|s')
//   J_Q_l  = mean_b w_b 1/2 (Q_l(s, a) - y)^2                   (w: PER weights, else 1)
//   J_pi   = mean_b alpha log pi(a~|s) - min_l Q_l(s, a~),       a~ = f(eps; s) (reparameterised),
//            with the critics as just updated (the order of SB3, SpinningUp and pranz24)
//   J(alpha) (eq. 22) = alpha mean_b (-log pi(a~|s) - H0)       (log pi from the same sample, detached)
//   Qbar_l <- tau Q_l + (1 - tau) Qbar_l after every update.
// v1 (Haarnoja et al. 2018a; the EAC replication's eqs. 4-6, with the two Q-functions and their
// minimum that 2018a Sec. 4.2 uses, where the EAC text writes a single Q):
//   J_V    = mean_b 1/2 (V(s) - (min_l Q_l(s, a~) - alpha log pi(a~|s)))^2
//   y      = r + gamma (1 - terminated) Vbar(s')
//   J_Q_l  = mean_b w_b 1/2 (Q_l(s, a) - y)^2
//   J_pi   = mean_b alpha log pi(a~|s) - min_l Q_l(s, a~)        (all from the same pre-update
//            networks, as the original code builds one graph and steps every optimiser together)
//   Vbar <- tau V + (1 - tau) Vbar.
// The temperature used throughout one update is its value at the start of the update.
// PER priorities (eq. 23): p_b = mean_l |Q_l(s, a) - y_l| with y_l the target through critic l's own
// target network (per_td_target = per_critic) or the shared y (min).
#include <memory>
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "algos/common/critic_ensemble.hpp"
#include "algos/common/squashed_gaussian_policy.hpp"
#include "algos/common/state_value.hpp"
#include "algos/sac/sac_settings.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

template <typename T>
struct SacBatch {
  nn::ConstMatRef<T> obs, action, next_obs;          // dim x B
  nn::ConstWeightsRef<T> reward, terminated, weight;  // 1 x B
};

struct SacUpdateStats {
  double critic_loss = 0, actor_loss = 0, alpha = 0, alpha_loss = 0, value_loss = 0;
  double entropy = 0;  // -mean log pi(a~|s)
  double q_mean = 0;   // mean over critics and batch of Q_l(s, a)
  double td_error_mean = 0, td_error_max = 0;  // of mean_l |Q_l(s, a) - y|
};

template <typename T>
class SacCore {
 public:
  SacCore(const SacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng);

  const SacSettings& settings() const { return s_; }
  int critic_count() const { return critics_.size(); }
  double alpha() const;
  double target_entropy() const { return s_.target_entropy_per_dim * action_dim_; }

  // One full update: losses, gradients, optimiser steps, target updates, finiteness checks.
  // noise: the policy's reparameterisation noise. No allocation.
  void update(const SacBatch<T>& batch, Rng& noise, SacUpdateStats& stats);
  // |TD error| of each sample for PER (eq. 23), from the last update (first B entries).
  const std::vector<double>& priorities() const { return priority_; }

  // The pieces of update(), exposed so tests can check each loss and gradient; each zeroes and then
  // fills the gradients of the networks it trains, and steps nothing.
  void compute_q_target(const SacBatch<T>& batch, Rng& noise);          // v2: y (and y_l)
  T critic_loss_and_grad(const SacBatch<T>& batch);                    // uses y; sum over critics
  T actor_loss_and_grad(const SacBatch<T>& batch, Rng& noise);         // samples a~ on s
  T value_target_and_loss_grad(const SacBatch<T>& batch);              // v1: after actor_loss_and_grad
  void compute_v1_q_target(const SacBatch<T>& batch);                  // v1: y from Vbar(s')
  T alpha_loss_and_grad();                                             // from the last actor sample
  const nn::RowVec<T>& q_target_values() const { return y_; }
  double log_alpha_grad() const { return log_alpha_grad_; }

  SquashedGaussianPolicy<T>& policy() { return policy_; }
  QCritic<T>& critic(int l) { return critics_.critic(l); }
  QCritic<T>& target_critic(int l) { return critics_.target(l); }
  nn::Sequential<T>& value() { return value_.net(); }
  nn::Sequential<T>& target_value() { return value_.target(); }
  T& log_alpha() { return log_alpha_(0); }

  UpdateCost update_cost(int batch) const;

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  void check_parameters() const;

  SacSettings s_;
  int obs_dim_, action_dim_, max_batch_;
  SquashedGaussianPolicy<T> policy_;
  CriticEnsemble<T> critics_;  // v2: with Polyak targets
  StateValue<T> value_;        // v1 only
  nn::Vec<T> log_alpha_, log_alpha_grad_vec_;  // size 1 (what Adam steps)
  optim::Adam<T> policy_opt_, alpha_opt_;

  typename SquashedGaussianPolicy<T>::Pass pi_pass_, next_pass_;
  nn::RowVec<T> y_, min_q_, dlogp_;
  std::vector<nn::RowVec<T>> y_own_;  // per critic: the target through its own target network (eq. 23)
  nn::Mat<T> daction_;
  std::vector<double> priority_;
  double log_alpha_grad_ = 0;
  double last_entropy_ = 0;
};

extern template class SacCore<float>;
extern template class SacCore<double>;

}  // namespace rlrepro::algos
