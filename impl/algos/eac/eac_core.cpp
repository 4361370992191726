#include "algos/eac/eac_core.hpp"

#include <cmath>
#include <numbers>

#include "algos/common/finite.hpp"
#include "core/error.hpp"
#include "distributions/log_std_bounds.hpp"
#include "distributions/standard_normal.hpp"

namespace rlrepro::algos {

template <typename T>
EacCore<T>::EacCore(const EacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng)
    : s_(settings), obs_dim_(obs_dim), action_dim_(action_dim), max_batch_(max_batch),
      policy_((s_.validate(), obs_dim), action_dim, s_.hidden, init_rng, T(s_.log_std_min), T(s_.log_std_max)),
      // Initial weights in the order policy, critics, V, transition, inverse, as before the components existed.
      critics_({.count = s_.twin_q ? 2 : 1, .hidden = s_.hidden, .lr = s_.lr, .targets = false, .keys = CriticKeys::Indexed},
               obs_dim, action_dim, max_batch, init_rng),
      value_(obs_dim, s_.hidden, s_.lr, max_batch, init_rng),
      policy_opt_(policy_.net().param_count(), optim::AdamConfig{.lr = s_.lr}),
      transition_opt_(0, optim::AdamConfig{.lr = s_.model_lr}),
      inverse_opt_(0, optim::AdamConfig{.lr = s_.model_lr}) {
  const T lo = T(s_.model_log_std_min), hi = T(s_.model_log_std_max);
  transition_ = GaussianModel<T>(obs_dim, action_dim, obs_dim, s_.model_hidden, init_rng, lo, hi,
                                 s_.transition_predicts_delta, s_.transition_log_std_bound == "soft");
  inverse_ = GaussianModel<T>(obs_dim, obs_dim, action_dim, s_.model_hidden, init_rng, lo, hi, false);
  transition_opt_ = optim::Adam<T>(transition_.net().param_count(), optim::AdamConfig{.lr = s_.model_lr});
  inverse_opt_ = optim::Adam<T>(inverse_.net().param_count(), optim::AdamConfig{.lr = s_.model_lr});

  pi_pass_ = policy_.make_pass(max_batch);
  replay_pass_ = transition_.make_pass(max_batch);
  imagined_pass_ = transition_.make_pass(max_batch);
  inverse_pass_ = inverse_.make_pass(max_batch);
  eps_ = daction_ = daction_l_ = du_ = nn::Mat<T>::Zero(action_dim, max_batch);
  eta_ = ds_hat_ = nn::Mat<T>::Zero(obs_dim, max_batch);
  f_ = log_pi_ = min_q_ = y_ = dlogp_ = nn::RowVec<T>::Zero(max_batch);
}

template <typename T>
T EacCore<T>::transition_loss_and_grad(const EacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  transition_.net().zero_grad();
  transition_.forward(b.obs, b.action, replay_pass_);
  transition_.log_prob(b.next_obs, replay_pass_);
  dlogp_.head(B).setConstant(T(-1) / T(B));
  transition_.log_prob_backward(b.next_obs, dlogp_.head(B), replay_pass_);
  transition_.backward_params(replay_pass_);
  return -replay_pass_.logp.head(B).sum() / T(B);
}

template <typename T>
void EacCore<T>::sample_empowerment(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& eps,
                                    const nn::ConstMatRef<T>& eta) {
  const Eigen::Index B = obs.cols();
  policy_.sample_with_noise(obs, eps, pi_pass_);
  const auto action = pi_pass_.action.leftCols(B);
  transition_.forward(obs, action, imagined_pass_);
  transition_.sample(eta, imagined_pass_);
  if (eta.data() != eta_.data()) eta_.leftCols(B) = eta;  // kept for the path derivative
  inverse_.forward(obs, imagined_pass_.sample.leftCols(B), inverse_pass_);
  inverse_.log_prob(pi_pass_.pre_tanh.leftCols(B), inverse_pass_);
  const T log_2pi = T(std::log(2 * std::numbers::pi));
  for (Eigen::Index i = 0; i < B; ++i) {
    // Gaussian density of u along the reparameterised path (choice (c) of the header).
    log_pi_(i) = -T(0.5) * pi_pass_.eps.col(i).squaredNorm() - pi_pass_.log_std.col(i).sum() -
                 T(0.5) * T(action_dim_) * log_2pi;
    f_(i) = inverse_pass_.logp(i) - log_pi_(i);
  }
  critics_.min_q(obs, action, min_q_);
  sampled_batch_ = static_cast<int>(B);
}

template <typename T>
T EacCore<T>::actor_loss_and_grad(const EacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  if (sampled_batch_ != B) fail("eac: actor_loss_and_grad needs sample_empowerment on the same batch first");
  policy_.net().zero_grad();
  const T beta = T(s_.beta);
  auto da = daction_.leftCols(B);
  // Through the min of the critics: each sample's gradient passes through its minimum critic.
  critics_.min_action_gradient(T(-1) / T(B), da);
  // Through p_chi: its density of u and its input s^ (chi's gradients untouched).
  const auto u = pi_pass_.pre_tanh.leftCols(B);
  dlogp_.head(B).setConstant(-beta / T(B));
  inverse_.log_prob_backward(u, dlogp_.head(B), inverse_pass_);
  auto du = du_.leftCols(B);
  du = inverse_pass_.dtarget.leftCols(B);
  inverse_.input_gradient_x2(inverse_pass_, ds_hat_.leftCols(B));
  // Through s^ = mean_xi(s, a~) + sigma_xi(s, a~) eta into a~ (xi's gradients untouched).
  transition_.sample_backward(eta_.leftCols(B), ds_hat_.leftCols(B), imagined_pass_);
  transition_.input_gradient_x2(imagined_pass_, daction_l_.leftCols(B));
  da += daction_l_.leftCols(B);
  // Into u through a~ = tanh(u), then into the policy head; log pi(u|s) adds -beta/B per log-std.
  const auto a = pi_pass_.action.leftCols(B);
  du.array() += da.array() * (T(1) - a.array().square());
  auto dmean = pi_pass_.dhead.topLeftCorner(action_dim_, B);
  auto dlog_std = pi_pass_.dhead.bottomLeftCorner(action_dim_, B);
  dmean = du;
  dlog_std = du.cwiseProduct(pi_pass_.log_std.leftCols(B).array().exp().matrix()).cwiseProduct(pi_pass_.eps.leftCols(B));
  dlog_std.array() -= beta / T(B);
  const auto out = pi_pass_.ws.outputs[pi_pass_.ws.output_of.back()].topLeftCorner(2 * action_dim_, B);
  dist::clamp_log_std_backward<T>(out.bottomRows(action_dim_), T(s_.log_std_min), T(s_.log_std_max), dlog_std, dlog_std);
  policy_.net().backward(pi_pass_.ws, pi_pass_.dhead.leftCols(B));
  T loss = T(0);
  for (Eigen::Index i = 0; i < B; ++i) loss += -min_q_(i) - beta * f_(i);
  return loss / T(B);
}

template <typename T>
T EacCore<T>::inverse_loss_and_grad() {
  const Eigen::Index B = sampled_batch_;
  if (B <= 0) fail("eac: inverse_loss_and_grad needs sample_empowerment first");
  inverse_.net().zero_grad();
  // u and s^ enter as data: the gradient reaches chi only (Sec. 4.1, eq. 14).
  dlogp_.head(B).setConstant(T(-1) / T(B));
  inverse_.log_prob_backward(pi_pass_.pre_tanh.leftCols(B), dlogp_.head(B), inverse_pass_);
  inverse_.backward_params(inverse_pass_);
  return -inverse_pass_.logp.head(B).sum() / T(B);
}

template <typename T>
T EacCore<T>::value_loss_and_grad(const EacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  if (sampled_batch_ != B) fail("eac: value_loss_and_grad needs sample_empowerment on the same batch first");
  const T beta = T(s_.beta);
  // eq. 9, pre-update networks
  return value_.loss_and_grad(b.obs, [&](Eigen::Index i) { return min_q_(i) + beta * f_(i); });
}

template <typename T>
void EacCore<T>::compute_q_target(const EacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const auto vbar = value_.bootstrap(b.next_obs);
  const T gamma = T(s_.gamma), scale = T(s_.reward_scale);
  for (Eigen::Index i = 0; i < B; ++i) y_(i) = scale * b.reward(i) + gamma * (T(1) - b.terminated(i)) * vbar(0, i);
}

template <typename T>
T EacCore<T>::critic_loss_and_grad(const EacBatch<T>& b) {
  return critics_.td_loss_and_grad(b.obs, b.action, y_);
}

template <typename T>
void EacCore<T>::check_parameters() const {
  require_all_finite(policy_.net().params(), "actor parameters");
  critics_.check_parameters();
  value_.check_parameters();
  require_all_finite(transition_.net().params(), "transition model parameters");
  require_all_finite(inverse_.net().params(), "inverse-dynamics model parameters");
}

template <typename T>
void EacCore<T>::update(const EacBatch<T>& b, Rng& noise, EacUpdateStats& st) {
  const Eigen::Index B = b.obs.cols();
  if (B <= 0 || B > max_batch_) fail("eac: batch of ", B, " outside 1..", max_batch_);
  const T transition_loss = transition_loss_and_grad(b);
  require_finite(double(transition_loss), "transition loss");
  dist::fill_standard_normal<T>(noise, eps_.leftCols(B));
  dist::fill_standard_normal<T>(noise, eta_.leftCols(B));
  sample_empowerment(b.obs, eps_.leftCols(B), eta_.leftCols(B));
  const T actor_loss = actor_loss_and_grad(b);
  require_finite(double(actor_loss), "actor loss");
  const T inverse_loss = inverse_loss_and_grad();
  require_finite(double(inverse_loss), "inverse-dynamics loss");
  const T value_loss = value_loss_and_grad(b);
  require_finite(double(value_loss), "value loss");
  compute_q_target(b);
  const T critic_loss = critic_loss_and_grad(b);
  require_finite(double(critic_loss), "critic loss");

  policy_opt_.step(policy_.net().params(), policy_.net().grads());
  value_.step();
  critics_.step();
  transition_opt_.step(transition_.net().params(), transition_.net().grads());
  inverse_opt_.step(inverse_.net().params(), inverse_.net().grads());
  value_.soft_update_target(s_.tau);
  check_parameters();

  st.critic_loss = double(critic_loss);
  st.actor_loss = double(actor_loss);
  st.value_loss = double(value_loss);
  st.transition_loss = double(transition_loss);
  st.inverse_loss = double(inverse_loss);
  double f_sum = 0, logp_sum = 0;
  for (Eigen::Index i = 0; i < B; ++i) {
    f_sum += double(f_(i));
    logp_sum += double(log_pi_(i));
  }
  st.empowerment = f_sum / double(B);
  st.log_pi = logp_sum / double(B);
  st.q_mean = critics_.q_sa_mean(B);
}

template <typename T>
UpdateCost EacCore<T>::update_cost(int B) const {
  UpdateCost c;
  const auto& pi = policy_.net();
  const auto& model = transition_.net();
  const auto& inverse = inverse_.net();
  add_forward(model, B, c);  // J_P: P_xi(s'|s, a) of replayed transitions
  add_backward(model, B, true, 0, c);
  add_forward(pi, B, c);  // u, a~ ~ pi(s)
  add_forward(model, B, c);  // s^ ~ P_xi(.|s, a~)
  add_forward(inverse, B, c);  // p_chi(u|s, s^)
  critics_.add_forward_cost(B, c);  // Q_l(s, a~)
  // dJ_pi/da~: through each sample's minimum critic (one pass of B columns in all), then through
  // p_chi into s^, P_xi into a~, and the policy.
  critics_.add_action_gradient_cost(B, c);
  add_backward(inverse, B, false, obs_dim_, c);
  add_backward(model, B, false, action_dim_, c);
  add_backward(pi, B, true, 0, c);
  add_backward(inverse, B, true, 0, c);  // J_p, on the forward pass above
  value_.add_cost(B, c);      // J_V and Vbar(s')
  critics_.add_td_cost(B, c);  // J_Q_l
  return c;
}

template <typename T>
void EacCore<T>::save(ArchiveWriter& w, const std::string& p) const {
  policy_.save(w, p + "policy.");
  policy_opt_.save(w, p + "policy_opt");
  critics_.save(w, p);
  value_.save(w, p);
  transition_.save(w, p + "transition.");
  transition_opt_.save(w, p + "transition_opt");
  inverse_.save(w, p + "inverse.");
  inverse_opt_.save(w, p + "inverse_opt");
}

template <typename T>
void EacCore<T>::load(const ArchiveReader& r, const std::string& p) {
  policy_.load(r, p + "policy.");
  policy_opt_.load(r, p + "policy_opt");
  critics_.load(r, p);
  value_.load(r, p);
  transition_.load(r, p + "transition.");
  transition_opt_.load(r, p + "transition_opt");
  inverse_.load(r, p + "inverse.");
  inverse_opt_.load(r, p + "inverse_opt");
}

template class EacCore<float>;
template class EacCore<double>;

}  // namespace rlrepro::algos
