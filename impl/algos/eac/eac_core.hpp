#pragma once
// The EAC update (empowered actor-critic; Leibfried et al. 2019 as written down by the replication,
// eqs. 8-14 and Sec. 4.1-4.3), templated on the scalar so the tests can check every loss and
// gradient in double. SAC v1 (V, target V, twin Q, tanh-Gaussian policy; sac_core.hpp) plus two
// learned Gaussian models (gaussian_model.hpp):
//   P_xi(s'|s, a)    transition model, mean s + m_xi(s, a) (transition_predicts_delta), sigma_xi(s, a)
//   p_chi(u|s, s')   inverse-dynamics model, over the policy's pre-tanh action u (see (c) below)
//
// The losses on a minibatch (s_b, a_b, r_b, s'_b, d_b) of B replayed transitions. One sample per
// state: eps_b ~ N(0, I) gives u_b = mu_phi(s_b) + sigma_phi(s_b) eps_b, a~_b = tanh(u_b), and
// eta_b ~ N(0, I) gives s^_b = mean_xi(s_b, a~_b) + sigma_xi(s_b, a~_b) eta_b ~ P_xi(.|s_b, a~_b).
//   f_b    = log p_chi(u_b | s_b, s^_b) - log pi_phi(u_b | s_b)                (f of Sec. 3, one sample)
//   J_P    = -1/B sum_b log P_xi(s'_b | s_b, a_b)                               (eq. 12, replayed a_b)
//   J_p    = -1/B sum_b log p_chi(u_b | s_b, s^_b), u and s^ detached           (eq. 11, Sec. 4.1)
//   J_V    = 1/B sum_b 1/2 (V_psi(s_b) - [min_l Q_l(s_b, a~_b) + beta f_b])^2  (eq. 9, target detached)
//   J_Q_l  = 1/B sum_b 1/2 (Q_l(s_b, a_b) - y_b)^2,  y_b = alpha r_b + gamma (1 - d_b) Vbar(s'_b)
//                                                                               (SAC's J_Q, eq. 5)
//   J_pi   = -1/B sum_b [min_l Q_l(s_b, a~_b) + beta f_b]                       (eq. 10)
//   Vbar <- tau V + (1 - tau) Vbar.
// Eq. 13: grad_phi J_pi by reparameterisation, eps and eta fixed, through every function of the
// graph of Fig. 1: a~ enters Q_l and P_xi, s^ enters p_chi, u enters p_chi's density and log pi:
//   dJ/du = dJ/da~ (1 - a~^2) + dJ/du|_{p_chi},   dJ/da~ = -1/B dQ/da~ + (dJ/ds^)(ds^/da~),
//   dJ/ds^ = -beta/B d log p_chi/ds^,             ds^/da~ = d mean_xi/da~ + diag(eta) d sigma_xi/da~,
//   and along the path log pi(u|s) = -|eps|^2/2 - sum log sigma_phi - |A| log(2 pi)/2, so log pi adds
//   +beta/B * (-1) to dJ/d log sigma_phi; dJ/dmu = dJ/du, dJ/d log sigma = dJ/du . sigma eps + that.
// Eq. 14: grad_chi J_p moves inside the expectation; the inverse loss reaches chi alone.
//
// Choices the paper and the replication leave open, and ours:
//  (a) Which parameters each loss trains. Each objective is minimised over its own argument only
//      (J_pi over phi, J_p over chi, J_P over xi, J_V over psi, J_Q over theta): J_pi's gradient flows
//      THROUGH P_xi and p_chi to phi (Fig. 1, eq. 13) but does not change xi or chi.
//  (b) The sample. One (eps, eta) per state, shared by J_pi, J_V's target and J_p, as one PyTorch
//      graph would share it; every gradient is computed from the pre-update networks and the
//      optimisers then step together (SAC v1's order in sac_core.hpp).
//  (c) The action variable of p_chi. The policy's action is a~ = tanh(u). p_chi is a Gaussian over u
//      and log pi in f is the Gaussian density of u: the ratio p(u|s,s')/pi(u|s) equals
//      p(a~|s,s')/pi(a~|s) for the distribution p_chi induces on a~ (the Jacobian of tanh cancels),
//      so f is the same mutual-information integrand, while a Gaussian over u is exact for the
//      linear-Gaussian worlds of the analytic test and needs no density on the bounded box.
//  (d) Twin Q with the minimum (SAC 2018a Sec. 4.2), where the text writes one Q.
//  (e) P_xi predicts the change of state by default (mean = s + m_xi); the text writes P_xi(s'|s,a)
//      only. Both models bound log sigma smoothly to (model_log_std_min, model_log_std_max) (Sec. 4.3).
//  (f) beta, alpha (reward_scale) and sizes: eac_settings.hpp.
//  (g) The schedule: one update of all five objectives per env step (the replication: "at every
//      iteration"), the first at env step start_steps after uniformly random actions (SAC v1's).
//  (h) The evaluation action: tanh of the policy's mean (SAC's), scaled to the env's box.
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "algos/common/critic_ensemble.hpp"
#include "algos/common/squashed_gaussian_policy.hpp"
#include "algos/common/state_value.hpp"
#include "algos/eac/eac_settings.hpp"
#include "algos/eac/gaussian_model.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

template <typename T>
struct EacBatch {
  nn::ConstMatRef<T> obs, action, next_obs;  // dim x B; action in [-1, 1]
  nn::ConstWeightsRef<T> reward, terminated;  // 1 x B
};

struct EacUpdateStats {
  double critic_loss = 0, actor_loss = 0, value_loss = 0;
  double transition_loss = 0;  // J_P (eq. 12)
  double inverse_loss = 0;     // J_p (eq. 11)
  double empowerment = 0;      // mean_b f_b
  double log_pi = 0;           // mean_b log pi(u_b|s_b)
  double q_mean = 0;           // mean over critics and batch of Q_l(s, a)
};

template <typename T>
class EacCore {
 public:
  EacCore(const EacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng);

  const EacSettings& settings() const { return s_; }
  int critic_count() const { return critics_.size(); }

  // One full update: every loss and gradient, optimiser steps, target update, finiteness checks.
  void update(const EacBatch<T>& batch, Rng& noise, EacUpdateStats& stats);

  // The pieces of update(), for the tests. Each *_loss_and_grad zeroes and then fills the gradients
  // of the network(s) its loss trains, and steps nothing.
  T transition_loss_and_grad(const EacBatch<T>& batch);                      // eq. 12
  // Draws u, a~, s^ and evaluates f (eps: |A| x B, eta: obs_dim x B).
  void sample_empowerment(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& eps,
                          const nn::ConstMatRef<T>& eta);
  T actor_loss_and_grad(const EacBatch<T>& batch);                           // eq. 10, 13; after sample
  T inverse_loss_and_grad();                                                 // eq. 11, 14; after sample
  T value_loss_and_grad(const EacBatch<T>& batch);                           // eq. 9; after actor
  void compute_q_target(const EacBatch<T>& batch);
  T critic_loss_and_grad(const EacBatch<T>& batch);
  const nn::RowVec<T>& empowerment_values() const { return f_; }             // f_b of the last sample
  const nn::RowVec<T>& q_target_values() const { return y_; }

  SquashedGaussianPolicy<T>& policy() { return policy_; }
  QCritic<T>& critic(int l) { return critics_.critic(l); }
  nn::Sequential<T>& value() { return value_.net(); }
  nn::Sequential<T>& target_value() { return value_.target(); }
  GaussianModel<T>& transition() { return transition_; }
  GaussianModel<T>& inverse() { return inverse_; }

  // The GEMMs of one update() on `batch` columns, the transition and inverse models included.
  UpdateCost update_cost(int batch) const;
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  void check_parameters() const;

  EacSettings s_;
  int obs_dim_, action_dim_, max_batch_;
  SquashedGaussianPolicy<T> policy_;
  CriticEnsemble<T> critics_;
  StateValue<T> value_;
  GaussianModel<T> transition_, inverse_;
  optim::Adam<T> policy_opt_, transition_opt_, inverse_opt_;

  typename SquashedGaussianPolicy<T>::Pass pi_pass_;
  typename GaussianModel<T>::Pass replay_pass_, imagined_pass_, inverse_pass_;
  nn::Mat<T> eps_, eta_, daction_, daction_l_, ds_hat_, du_;
  nn::RowVec<T> f_, log_pi_, min_q_, y_, dlogp_;
  int sampled_batch_ = 0;
};

extern template class EacCore<float>;
extern template class EacCore<double>;

}  // namespace rlrepro::algos
