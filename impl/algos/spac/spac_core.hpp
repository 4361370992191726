#pragma once
// The SPAC update (sparse Tsallis actor-critic; seed spac-sparse-tsallis-actor-critic.txt) on a
// minibatch, templated on the scalar so the tests can check every loss and gradient in double.
//
// Derivation. The formulas of our copy of the paper are damaged; what is certain (issue 9) and
// re-derived here. The paper numbers four displays: (1) the regularised MDP objective E[r] + C(pi),
// (2) and (3) the soft and the sparse optimal policies (Sec. III), and (4) the gradient of L_V
// (Sec. IV-B); the rest are unnumbered and cited below by section, with our own tags (eq. P, V, Q)
// for the three losses. (D2) is (1) with C = alpha W.
//
// (D1) Sparse Tsallis entropy of a density (Lee et al.'s 1/2 sum_a pi (1 - pi) carried to densities):
//        W(pi)(s) = 1/2 (1 - int pi(a|s)^2 da) = 1/2 E_{a~pi}[1 - pi(a|s)].
// (D2) Sparse-MDP objective (Sec. IV-A, "J(pi) = int d(s) V(s) ds"), with
//        V(s)    = E_{a~pi}[Q(s, a)] + alpha W(pi)(s) = E_{a~pi}[Q(s, a) + alpha/2 (1 - pi(a|s))],
//        Q(s, a) = r(s, a) + gamma E_{s'}[V(s')]          (the paper's sparse Bellman equation, Sec. IV-B).
// (D3) Policy gradient (Sec. IV-A; the paper's chain of equations, re-derived). Differentiating V(s)
//      by the product rule: d/dphi int pi Q da = int (d pi) Q da + int pi dQ da, and
//      dQ/dphi = gamma E_{s'} dV(s')/dphi; unrolling gives, over the discounted visitation d^pi,
//        dJ/dphi = E_{s~d^pi} [ E_{a~pi} [ d log pi(a|s)/dphi Q(s, a) ] + alpha dW(pi)(s)/dphi ].
//      The paper then replaces d^pi by the replay memory M (off-policy, citing Degris et al.), and
//      subtracts the baseline E_a Q(s, a) ("grad log pi (Q(s_t, a_t) - E_{a_t}[Q(s_t, a_t)])"), which
//      leaves the expectation unchanged because E_{a~pi}[d log pi] = 0 for any b(s) independent of a.
//      The regulariser's gradient: dW/dphi = -1/2 d/dphi int pi^2 da, which we take in closed form
//      (DiagGaussian / GaussianMixture::integral_pi_squared_backward). The paper's displayed estimator
//      writes the regulariser as "+ 1/2 (1 - alpha) ..." where the symbols are lost; the only
//      reading consistent with (D2) is the gradient of alpha/2 (1 - int pi^2).
//      Surrogate minimised here (Q, b held constant, a_b ~ pi(.|s_b) one sample per replayed state):
//        L_pi(phi) = -(1/B) sum_b [ (Q(s_b, a_b) - b(s_b)) log pi_phi(a_b|s_b) + alpha/2 (1 - I_phi(s_b)) ],
//        I_phi(s) = int pi_phi(a|s)^2 da = E_pi[pi].                                        (eq. P)
//      Reported actor_loss: the objective estimate -(1/B) sum_b [Q(s_b, a_b) + alpha/2 (1 - I(s_b))].
// (D4) V loss (Sec. IV-B, the squared sparse Bellman residual, "eq. (4)" of the paper):
//        L_V = (1/B) sum_b 1/2 (V(s_b) - [Q(s_b, a_b) + alpha/2 (1 - I(s_b))])^2,            (eq. V)
//      the expectation over a approximated by the paper's one-sample Monte Carlo for Q; the
//      Tsallis part E_pi[1 - pi] in closed form, 1 - I(s): it is exact for both policy families
//      (the MC estimate 1 - pi(a_b|s_b) is unbiased -- tests/spac checks this -- but its variance
//      grows like I(s)^2 as the policy narrows), and it is the same quantity the actor's
//      regulariser uses. (The paper's damaged text shows "Q + alpha (V - Q)" inside E_a; with (D2)
//      that cannot be a fixed point of V = E[Q] + alpha W, so we follow the target.)
// (D5) Q loss (Sec. IV-B, "L_Q = E 1/M (Q - (r + E V(s')))^2", gradient "grad Q (Q - r - E V(s'))"):
//        L_Q = (1/B) sum_b 1/2 (Q(s_b, a_b) - y_b)^2,  y_b = r_b + gamma (1 - terminated_b) Vbar(s'_b),   (eq. Q)
//      the 1/2 making the paper's stated gradient exact; gamma is written explicitly (the text
//      omits it in L_Q, but its Bellman equation (D2) and the SAC it builds on have it).
// (D6) Target V (Sec. IV-B, "moving average of the source value function", as SAC v1):
//        Vbar <- tau V + (1 - tau) Vbar after every update (Algorithm 1's last line, damaged, reads as
//        a (1 - ...) mixture, which we take to be this Polyak average).
//
// Choices the paper leaves open (each settable in SpacSettings):
//   - one Q network (the paper names three networks; no twin-Q minimum);
//   - the baseline b(s) for E_a Q(s, a): by default "value": b(s) = V(s) - alpha/2 (1 - I(s)), i.e.
//     E_a Q read off the V network through (D2) (V(s) before this update; no extra network or
//     forward pass; bias in V only changes the variance, not the expectation, of the gradient).
//     "sample": b(s) = Q(s, a'_b) with a'_b a second independent draw (unbiased for E_a Q, one more
//     Q forward); "none": b = 0;
//   - actions outside the env's box: the Gaussian (or mixture) sample a is unbounded; the env, the
//     replay memory and the critic see clip(a, -1, 1) (unit box; ActionScaling maps it to the env),
//     while log pi is always of the unclipped a, so (eq. P) stays an unbiased likelihood-ratio
//     gradient of E_a[Q(s, clip(a))] -- the critic of clipped actions is exactly the env's;
//   - all three losses use the networks as they were at the start of the update (same sample a_b),
//     then all three optimisers step (as SAC v1's reference code and sac_core's v1 path);
//   - the update schedule: Algorithm 1 (damaged) takes its gradient steps after each episode's
//     roll-out, with no count of steps and a garbled "(1 - gamma) grad L" line; we take SAC's one
//     update per env step (updates_per_step) after start_steps uniformly random steps;
//   - the network sizes for MuJoCo: Sec. V-B says only that all methods share "identical
//     multi-layer perceptrons"; we use 256-256 ReLU (Sec. V-C's Torcs networks and SAC's); 100-100
//     for the multi-goal worlds (Sec. V-A). The value of alpha: never stated (Fig. 4 sweeps it
//     without numbers in our text); SAC's 0.2;
//   - the policy's parameterisation: unsquashed (no tanh, so E_pi[pi] has a closed form), log-std
//     clamped to [-20, 2], mixture weights a softmax of logits (spac_policy.hpp);
//   - the evaluation action (the paper does not say how it evaluates): the Gaussian's mean, or the
//     mean of the most probable mixture component, clipped to the box;
//   - SAC's defaults for everything else (see spac_settings.hpp).
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "algos/common/critic_ensemble.hpp"
#include "algos/common/state_value.hpp"
#include "algos/spac/spac_policy.hpp"
#include "algos/spac/spac_settings.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

template <typename T>
struct SpacBatch {
  nn::ConstMatRef<T> obs, action, next_obs;          // dim x B; actions in the unit box
  nn::ConstWeightsRef<T> reward, terminated;         // 1 x B
};

struct SpacUpdateStats {
  double critic_loss = 0, value_loss = 0, actor_loss = 0;
  double q_mean = 0;       // mean Q(s, a) over the replayed batch
  double pi_sq_mean = 0;   // mean over the batch of E_pi[pi(.|s)] (closed form)
  double tsallis = 0;      // mean W = 1/2 (1 - E_pi[pi])
  double policy_std = 0;   // mean over batch, dimensions (and components) of sigma
};

template <typename T>
class SpacCore {
 public:
  SpacCore(const SpacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng);

  const SpacSettings& settings() const { return s_; }

  // One full update: losses, gradients, optimiser steps, target update, finiteness checks. No allocation.
  void update(const SpacBatch<T>& batch, Rng& noise, SpacUpdateStats& stats);

  // The pieces of update(), in this order, so tests can check each loss and gradient; each zeroes and
  // fills the gradients of the network it trains and steps nothing.
  void sample_actions(const SpacBatch<T>& batch, Rng& noise);  // a_b ~ pi(.|s_b), Q(s_b, clip(a_b)), baseline draw
  T value_loss_and_grad(const SpacBatch<T>& batch);             // (eq. V); also keeps V(s) for the baseline
  T actor_loss_and_grad(const SpacBatch<T>& batch);             // (eq. P); returns the surrogate's value
  void compute_q_target(const SpacBatch<T>& batch);             // y of (eq. Q)
  T critic_loss_and_grad(const SpacBatch<T>& batch);            // (eq. Q)
  // (eq. P) re-evaluated by a forward pass only, with the sampled actions, Q values and baselines of
  // the last actor_loss_and_grad held fixed: the function whose gradient actor_loss_and_grad takes.
  T actor_surrogate(const SpacBatch<T>& batch);

  SpacPolicy<T>& policy() { return policy_; }
  QCritic<T>& critic() { return critics_.critic(0); }
  nn::Sequential<T>& value() { return value_.net(); }
  nn::Sequential<T>& target_value() { return value_.target(); }
  const nn::RowVec<T>& q_target_values() const { return y_; }

  UpdateCost update_cost(int batch) const;
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  using Pass = typename SpacPolicy<T>::Pass;
  void check_parameters() const;
  // The mode-dependent loops, one instance per mode: the modes are template arguments, so the
  // loops compare no mode per sample (the regulariser's product stays unfused: see rounded()).
  template <SpacRegularizer R>
  T regulariser(const Pass& pass, Eigen::Index i) const;
  template <SpacRegularizer R>
  T value_loss_and_grad(const SpacBatch<T>& batch);
  template <SpacRegularizer R, SpacBaseline Bl>
  void actor_advantages(Eigen::Index batch);
  template <SpacRegularizer R>
  T actor_objective(const Pass& pass, Eigen::Index batch) const;
  template <SpacRegularizer R>
  double regulariser_sum(Eigen::Index batch) const;

  SpacSettings s_;
  int obs_dim_, action_dim_, max_batch_;
  SpacPolicy<T> policy_;
  CriticEnsemble<T> critics_;  // one Q network (the paper's)
  StateValue<T> value_;
  optim::Adam<T> policy_opt_;

  typename SpacPolicy<T>::Pass pi_pass_, pi_second_, pi_check_;
  nn::Mat<T> clipped_;                              // clip(a_b) (action_dim x max_batch)
  nn::RowVec<T> q_pi_, baseline_, y_, dlogp_, dpisq_, advantage_;
};

extern template class SpacCore<float>;
extern template class SpacCore<double>;

}  // namespace rlrepro::algos
