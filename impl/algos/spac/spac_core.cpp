#include "algos/spac/spac_core.hpp"

#include <algorithm>
#include <cmath>

#include "algos/common/finite.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

template <typename T>
SpacCore<T>::SpacCore(const SpacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng)
    : s_(settings), obs_dim_(obs_dim), action_dim_(action_dim), max_batch_(max_batch),
      policy_((s_.validate(), obs_dim), action_dim, s_.policy_components(), s_.hidden, init_rng, T(s_.log_std_min),
              T(s_.log_std_max)),
      // Initial weights in the order policy, Q, V, as before the components existed.
      critics_({.count = 1, .hidden = s_.hidden, .lr = s_.lr, .targets = false, .keys = CriticKeys::Single}, obs_dim,
               action_dim, max_batch, init_rng),
      value_(obs_dim, s_.hidden, s_.lr, max_batch, init_rng),
      policy_opt_(policy_.net().param_count(), optim::AdamConfig{.lr = s_.lr}) {
  pi_pass_ = policy_.make_pass(max_batch);
  pi_second_ = policy_.make_pass(max_batch);
  pi_check_ = policy_.make_pass(max_batch);
  clipped_ = nn::Mat<T>::Zero(action_dim, max_batch);
  q_pi_ = baseline_ = y_ = dlogp_ = dpisq_ = advantage_ = nn::RowVec<T>::Zero(max_batch);
}

template <typename T>
void SpacCore<T>::sample_actions(const SpacBatch<T>& b, Rng& noise) {
  const Eigen::Index B = b.obs.cols();
  policy_.sample(b.obs, noise, pi_pass_);
  clipped_.leftCols(B) = pi_pass_.action.leftCols(B).cwiseMax(T(-1)).cwiseMin(T(1));
  critics_.min_q(b.obs, clipped_.leftCols(B), q_pi_);  // one critic: Q itself
  if (s_.baseline == SpacBaseline::Sample) {
    policy_.sample(b.obs, noise, pi_second_);
    clipped_.leftCols(B) = pi_second_.action.leftCols(B).cwiseMax(T(-1)).cwiseMin(T(1));
    critics_.min_q(b.obs, clipped_.leftCols(B), baseline_);
  }
}

// The product leaves as a rounded value: the compiler may not fuse it into the caller's addition
// (an FMA). The SPAC curves were first computed with the regulariser chosen at run time, where every
// use saw the rounded product; fusing it changes the curves at about 1e-7 relative, and the checked-in
// runs would no longer be what this code computes.
namespace {
template <typename T>
T rounded(T v) {
#if defined(__GNUC__) && defined(__x86_64__)
  asm("" : "+x"(v));
#endif
  return v;
}
}  // namespace

// The regulariser's value at sample i of a pass: alpha/2 (1 - E_pi[pi](s)) for SPAC's sparse
// Tsallis entropy, -alpha log pi(a|s) of the sampled action for SAC's Shannon entropy.
template <typename T>
template <SpacRegularizer R>
T SpacCore<T>::regulariser(const Pass& pass, Eigen::Index i) const {
  if constexpr (R == SpacRegularizer::Shannon) return rounded(-T(s_.alpha) * pass.logp(i));
  else return rounded(T(0.5 * s_.alpha) * (T(1) - pass.pi_sq(i)));
}

template <typename T>
T SpacCore<T>::value_loss_and_grad(const SpacBatch<T>& b) {
  return s_.shannon() ? value_loss_and_grad<SpacRegularizer::Shannon>(b)
                      : value_loss_and_grad<SpacRegularizer::Tsallis>(b);
}

template <typename T>
template <SpacRegularizer R>
T SpacCore<T>::value_loss_and_grad(const SpacBatch<T>& b) {
  return value_.loss_and_grad(b.obs, [&](Eigen::Index i) { return q_pi_(i) + regulariser<R>(pi_pass_, i); });
}

// Tsallis: the likelihood-ratio term of E_a[Q] with the closed-form regulariser's own gradient
// (dpisq). Shannon: SAC v1's likelihood-ratio surrogate for E_a[alpha log pi - Q] as its authors
// wrote it for the mixture policy, log pi * sg(alpha log pi - Q + b): the regulariser enters the
// advantage (its score-function term alpha E[grad log pi] is zero in expectation and left out).
// Baselines: value b = V(s) (minus the Tsallis term, which has its own gradient); sample b = the
// regularised value of a second, independent action; none b = 0.
template <typename T>
template <SpacRegularizer R, SpacBaseline Bl>
void SpacCore<T>::actor_advantages(Eigen::Index B) {
  constexpr bool shannon = R == SpacRegularizer::Shannon;
  const T half_alpha = T(0.5 * s_.alpha);
  const nn::RowVec<T>& v_s = value_.values();  // V(s) before this update
  for (Eigen::Index i = 0; i < B; ++i) {
    T base = T(0);
    if constexpr (Bl == SpacBaseline::Value) base = shannon ? v_s(i) : v_s(i) - regulariser<R>(pi_pass_, i);
    else if constexpr (Bl == SpacBaseline::Sample) base = shannon ? baseline_(i) + regulariser<R>(pi_second_, i) : baseline_(i);
    advantage_(i) = q_pi_(i) + (shannon ? regulariser<R>(pi_pass_, i) : T(0)) - base;
    dlogp_(i) = -advantage_(i) / T(B);
    dpisq_(i) = shannon ? T(0) : half_alpha / T(B);  // d/dI of -alpha/2 (1 - I) / B
  }
}

// The surrogate's value over a pass that holds log pi (and E_pi[pi]) of the sampled actions.
template <typename T>
template <SpacRegularizer R>
T SpacCore<T>::actor_objective(const Pass& pass, Eigen::Index B) const {
  constexpr bool shannon = R == SpacRegularizer::Shannon;
  T loss = T(0);
  for (Eigen::Index i = 0; i < B; ++i) loss -= advantage_(i) * pass.logp(i) + (shannon ? T(0) : regulariser<R>(pass, i));
  return loss / T(B);
}

template <typename T>
T SpacCore<T>::actor_loss_and_grad(const SpacBatch<T>& b) {
  using R = SpacRegularizer;
  using Bl = SpacBaseline;
  const Eigen::Index B = b.obs.cols();
  const bool shannon = s_.shannon();
  switch (s_.baseline) {
    case Bl::Value: shannon ? actor_advantages<R::Shannon, Bl::Value>(B) : actor_advantages<R::Tsallis, Bl::Value>(B); break;
    case Bl::Sample: shannon ? actor_advantages<R::Shannon, Bl::Sample>(B) : actor_advantages<R::Tsallis, Bl::Sample>(B); break;
    case Bl::None: shannon ? actor_advantages<R::Shannon, Bl::None>(B) : actor_advantages<R::Tsallis, Bl::None>(B); break;
  }
  policy_.net().zero_grad();
  policy_.backward(pi_pass_, dlogp_.head(B), dpisq_.head(B));
  return shannon ? actor_objective<R::Shannon>(pi_pass_, B) : actor_objective<R::Tsallis>(pi_pass_, B);
}

template <typename T>
T SpacCore<T>::actor_surrogate(const SpacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  policy_.forward(b.obs, pi_check_);
  policy_.log_prob(pi_pass_.action.leftCols(B), pi_check_);
  return s_.shannon() ? actor_objective<SpacRegularizer::Shannon>(pi_check_, B)
                      : actor_objective<SpacRegularizer::Tsallis>(pi_check_, B);
}

template <typename T>
template <SpacRegularizer R>
double SpacCore<T>::regulariser_sum(Eigen::Index B) const {
  double reg = 0;
  for (Eigen::Index i = 0; i < B; ++i) reg += double(regulariser<R>(pi_pass_, i));
  return reg;
}

template <typename T>
void SpacCore<T>::compute_q_target(const SpacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const auto vbar = value_.bootstrap(b.next_obs);
  const T gamma = T(s_.gamma);
  for (Eigen::Index i = 0; i < B; ++i) y_(i) = b.reward(i) + gamma * (T(1) - b.terminated(i)) * vbar(0, i);
}

template <typename T>
T SpacCore<T>::critic_loss_and_grad(const SpacBatch<T>& b) {
  return critics_.td_loss_and_grad(b.obs, b.action, y_);
}

template <typename T>
void SpacCore<T>::check_parameters() const {
  require_all_finite(policy_.net().params(), "actor parameters");
  critics_.check_parameters();
  value_.check_parameters();
}

template <typename T>
void SpacCore<T>::update(const SpacBatch<T>& b, Rng& noise, SpacUpdateStats& st) {
  const Eigen::Index B = b.obs.cols();
  if (B <= 0 || B > max_batch_) fail("spac: batch of ", B, " outside 1..", max_batch_);
  sample_actions(b, noise);
  require_all_finite(pi_pass_.pi_sq.head(B), "E_pi[pi] of the policy");
  const T value_loss = value_loss_and_grad(b);
  require_finite(double(value_loss), "value loss");
  actor_loss_and_grad(b);
  compute_q_target(b);
  const T critic_loss = critic_loss_and_grad(b);
  require_finite(double(critic_loss), "critic loss");
  policy_opt_.step(policy_.net().params(), policy_.net().grads());
  value_.step();
  critics_.step();
  value_.soft_update_target(s_.tau);
  check_parameters();

  double obj = 0, pisq = 0, q_pi = 0;
  for (Eigen::Index i = 0; i < B; ++i) {
    q_pi += double(q_pi_(i));
    pisq += double(pi_pass_.pi_sq(i));
  }
  const double reg = s_.shannon() ? regulariser_sum<SpacRegularizer::Shannon>(B) : regulariser_sum<SpacRegularizer::Tsallis>(B);
  obj = (q_pi + reg) / double(B);
  const int ls = (policy_.is_mixture() ? policy_.components() : 1) * action_dim_;
  const auto log_std = pi_pass_.head.bottomLeftCorner(ls, B);
  double std_sum = 0;
  for (Eigen::Index c = 0; c < B; ++c)
    for (Eigen::Index r = 0; r < ls; ++r) std_sum += std::exp(double(log_std(r, c)));
  st.critic_loss = double(critic_loss);
  st.value_loss = double(value_loss);
  st.actor_loss = -obj;
  require_finite(st.actor_loss, "actor loss");
  st.q_mean = critics_.q_sa_mean(B);
  st.pi_sq_mean = pisq / double(B);
  st.tsallis = 0.5 * (1.0 - st.pi_sq_mean);
  st.policy_std = std_sum / double(B * ls);
}

template <typename T>
UpdateCost SpacCore<T>::update_cost(int B) const {
  UpdateCost c;
  const auto& pi = policy_.net();
  add_forward(pi, B, c);            // a ~ pi(s)
  critics_.add_forward_cost(B, c);  // Q(s, clip(a))
  if (s_.baseline == SpacBaseline::Sample) {
    add_forward(pi, B, c);
    critics_.add_forward_cost(B, c);
  }
  value_.add_cost(B, c);            // V(s) and its gradient, Vbar(s')
  add_backward(pi, B, true, 0, c);  // likelihood-ratio + regulariser gradient
  critics_.add_td_cost(B, c);       // Q(s, a) and its gradient
  return c;
}

template <typename T>
void SpacCore<T>::save(ArchiveWriter& w, const std::string& p) const {
  policy_.save(w, p + "policy.");
  policy_opt_.save(w, p + "policy_opt");
  critics_.save(w, p);
  value_.save(w, p);
}

template <typename T>
void SpacCore<T>::load(const ArchiveReader& r, const std::string& p) {
  policy_.load(r, p + "policy.");
  policy_opt_.load(r, p + "policy_opt");
  critics_.load(r, p);
  value_.load(r, p);
}

template class SpacCore<float>;
template class SpacCore<double>;

}  // namespace rlrepro::algos
