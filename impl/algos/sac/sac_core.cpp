#include "algos/sac/sac_core.hpp"

#include <cmath>

#include "algos/common/finite.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

template <typename T>
typename CriticEnsemble<T>::Config sac_critics(const SacSettings& s) {
  return {.count = s.twin_q ? 2 : 1, .hidden = s.hidden, .lr = s.lr, .targets = !s.v1(), .keys = CriticKeys::Indexed};
}

template <typename T>
SacCore<T>::SacCore(const SacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng)
    : s_(settings), obs_dim_(obs_dim), action_dim_(action_dim), max_batch_(max_batch),
      policy_((s_.validate(), obs_dim), action_dim, s_.hidden, init_rng, T(s_.log_std_min), T(s_.log_std_max)),
      // Initial weights in the order policy, critics, V (v1), as before the components existed.
      critics_(sac_critics<T>(s_), obs_dim, action_dim, max_batch, init_rng),
      value_(s_.v1() ? StateValue<T>(obs_dim, s_.hidden, s_.lr, max_batch, init_rng) : StateValue<T>()),
      policy_opt_(policy_.net().param_count(), optim::AdamConfig{.lr = s_.lr}),
      alpha_opt_(1, optim::AdamConfig{.lr = s_.alpha_lr}) {
  log_alpha_ = nn::Vec<T>::Constant(1, T(std::log(s_.auto_alpha ? s_.initial_alpha : std::max(s_.alpha, 1e-300))));
  // Drawn after every network's initial weights, so the networks are those of a run that starts
  // at initial_alpha, and only when asked, so such a run's init stream is untouched.
  if (s_.auto_alpha && s_.initial_log_alpha_sd > 0)
    log_alpha_(0) = T(std::log(s_.initial_alpha) + s_.initial_log_alpha_sd * init_rng.normal());
  log_alpha_grad_vec_ = nn::Vec<T>::Zero(1);
  pi_pass_ = policy_.make_pass(max_batch);
  next_pass_ = policy_.make_pass(max_batch);
  for (int l = 0; l < critics_.size(); ++l) y_own_.push_back(nn::RowVec<T>::Zero(max_batch));
  y_ = min_q_ = dlogp_ = nn::RowVec<T>::Zero(max_batch);
  daction_ = nn::Mat<T>::Zero(action_dim, max_batch);
  priority_.assign(max_batch, 0.0);
}

template <typename T>
double SacCore<T>::alpha() const {
  return s_.auto_alpha ? std::exp(double(log_alpha_(0))) : s_.alpha;
}

template <typename T>
void SacCore<T>::compute_q_target(const SacBatch<T>& b, Rng& noise) {
  if (s_.v1()) fail("sac: compute_q_target is the v2 target; v1 uses compute_v1_q_target");
  const Eigen::Index B = b.obs.cols();
  policy_.sample(b.next_obs, noise, next_pass_);
  critics_.min_target_q(b.next_obs, next_pass_.action.leftCols(B), min_q_);
  const T alpha = T(this->alpha()), gamma = T(s_.gamma);
  for (Eigen::Index i = 0; i < B; ++i) {
    const T bootstrap = gamma * (T(1) - b.terminated(i));
    const T entropy_term = alpha * next_pass_.logp(i);
    y_(i) = b.reward(i) + bootstrap * (min_q_(i) - entropy_term);
    for (size_t l = 0; l < y_own_.size(); ++l)
      y_own_[l](i) = b.reward(i) + bootstrap * (critics_.target_values(int(l))(i) - entropy_term);
  }
}

template <typename T>
void SacCore<T>::compute_v1_q_target(const SacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const auto vbar = value_.bootstrap(b.next_obs);
  const T gamma = T(s_.gamma);
  for (Eigen::Index i = 0; i < B; ++i) y_(i) = b.reward(i) + gamma * (T(1) - b.terminated(i)) * vbar(0, i);
  for (auto& yl : y_own_) yl.head(B) = y_.head(B);
}

template <typename T>
T SacCore<T>::critic_loss_and_grad(const SacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const bool own = s_.per_td_target == PerTdTarget::PerCritic;
  const T total = critics_.td_loss_and_grad(b.obs, b.action, y_, b.weight);
  const double critics = double(critics_.size());
  for (Eigen::Index i = 0; i < B; ++i) {
    double p = 0;
    for (int l = 0; l < critics_.size(); ++l)
      p += std::abs(double(critics_.q_sa(l)(i)) - double(own ? y_own_[l](i) : y_(i)));
    priority_[i] = p / critics;
  }
  return total;
}

template <typename T>
T SacCore<T>::actor_loss_and_grad(const SacBatch<T>& b, Rng& noise) {
  const Eigen::Index B = b.obs.cols();
  policy_.net().zero_grad();
  policy_.sample(b.obs, noise, pi_pass_);
  critics_.min_q(b.obs, pi_pass_.action.leftCols(B), min_q_);
  const T alpha = T(this->alpha());
  auto da = daction_.leftCols(B);
  critics_.min_action_gradient(T(-1) / T(B), da);
  T loss = T(0), logp_sum = T(0);
  for (Eigen::Index i = 0; i < B; ++i) {
    loss += alpha * pi_pass_.logp(i) - min_q_(i);
    logp_sum += pi_pass_.logp(i);
    dlogp_(i) = alpha / T(B);
  }
  last_entropy_ = -double(logp_sum) / double(B);
  policy_.backward(pi_pass_, da, dlogp_.head(B));
  return loss / T(B);
}

template <typename T>
T SacCore<T>::value_target_and_loss_grad(const SacBatch<T>& b) {
  const T alpha = T(this->alpha());
  // pre-update critics and policy
  return value_.loss_and_grad(b.obs, [&](Eigen::Index i) { return min_q_(i) - alpha * pi_pass_.logp(i); });
}

template <typename T>
T SacCore<T>::alpha_loss_and_grad() {
  const Eigen::Index B = pi_pass_.batch;
  const double h0 = target_entropy();
  double m = 0;
  for (Eigen::Index i = 0; i < B; ++i) m += -double(pi_pass_.logp(i)) - h0;
  m /= double(B);
  const double log_alpha = double(log_alpha_(0));
  double loss;
  if (s_.alpha_loss == AlphaLoss::Alpha) {
    loss = std::exp(log_alpha) * m;  // eq. 22; d/dlog(alpha) = alpha * m
    log_alpha_grad_ = loss;
  } else {
    loss = log_alpha * m;
    log_alpha_grad_ = m;
  }
  log_alpha_grad_vec_(0) = T(log_alpha_grad_);
  return T(loss);
}

template <typename T>
void SacCore<T>::check_parameters() const {
  require_all_finite(policy_.net().params(), "actor parameters");
  critics_.check_parameters();
  if (s_.v1()) value_.check_parameters();
  require_finite(double(log_alpha_(0)), "log alpha");
}

template <typename T>
void SacCore<T>::update(const SacBatch<T>& b, Rng& noise, SacUpdateStats& st) {
  const Eigen::Index B = b.obs.cols();
  if (B <= 0 || B > max_batch_) fail("sac: batch of ", B, " outside 1..", max_batch_);
  st.alpha = alpha();
  T critic_loss, actor_loss, value_loss = T(0);
  if (!s_.v1()) {
    compute_q_target(b, noise);
    critic_loss = critic_loss_and_grad(b);
    require_finite(double(critic_loss), "critic loss");
    critics_.step();
    actor_loss = actor_loss_and_grad(b, noise);
    require_finite(double(actor_loss), "actor loss");
    policy_opt_.step(policy_.net().params(), policy_.net().grads());
  } else {
    actor_loss = actor_loss_and_grad(b, noise);
    require_finite(double(actor_loss), "actor loss");
    value_loss = value_target_and_loss_grad(b);
    require_finite(double(value_loss), "value loss");
    compute_v1_q_target(b);
    critic_loss = critic_loss_and_grad(b);
    require_finite(double(critic_loss), "critic loss");
    policy_opt_.step(policy_.net().params(), policy_.net().grads());
    value_.step();
    critics_.step();
  }
  st.alpha_loss = 0;
  if (s_.auto_alpha) {
    st.alpha_loss = double(alpha_loss_and_grad());
    require_finite(st.alpha_loss, "alpha loss");
    alpha_opt_.step(log_alpha_, log_alpha_grad_vec_);
  }
  if (s_.v1())
    value_.soft_update_target(s_.tau);
  else
    critics_.soft_update_targets(s_.tau);
  check_parameters();

  st.critic_loss = double(critic_loss);
  st.actor_loss = double(actor_loss);
  st.value_loss = double(value_loss);
  st.entropy = last_entropy_;
  double td_sum = 0, td_max = 0;
  for (Eigen::Index i = 0; i < B; ++i) {
    double td = 0;
    for (int l = 0; l < critics_.size(); ++l) td += std::abs(double(critics_.q_sa(l)(i)) - double(y_(i)));
    td /= double(critics_.size());
    td_sum += td;
    td_max = std::max(td_max, td);
  }
  st.q_mean = critics_.q_sa_mean(B);
  st.td_error_mean = td_sum / double(B);
  st.td_error_max = td_max;
}

template <typename T>
UpdateCost SacCore<T>::update_cost(int B) const {
  UpdateCost c;
  const auto& pi = policy_.net();
  if (!s_.v1()) {
    add_forward(pi, B, c);  // a' ~ pi(s')
    critics_.add_forward_cost(B, c, true);
    critics_.add_td_cost(B, c);
  }
  add_forward(pi, B, c);  // a~ ~ pi(s)
  critics_.add_forward_cost(B, c);
  critics_.add_action_gradient_cost(B, c);
  add_backward(pi, B, true, 0, c);
  if (s_.v1()) {
    value_.add_cost(B, c);
    critics_.add_td_cost(B, c);
  }
  return c;
}

template <typename T>
void SacCore<T>::save(ArchiveWriter& w, const std::string& p) const {
  policy_.save(w, p + "policy.");
  policy_opt_.save(w, p + "policy_opt");
  critics_.save(w, p);
  if (s_.v1()) value_.save(w, p);
  w.put_array<T>(p + "log_alpha", log_alpha_.data(), {1});
  alpha_opt_.save(w, p + "alpha_opt");
}

template <typename T>
void SacCore<T>::load(const ArchiveReader& r, const std::string& p) {
  policy_.load(r, p + "policy.");
  policy_opt_.load(r, p + "policy_opt");
  critics_.load(r, p);
  if (s_.v1()) value_.load(r, p);
  r.get_array<T>(p + "log_alpha", log_alpha_.data(), {1});
  alpha_opt_.load(r, p + "alpha_opt");
}

template class SacCore<float>;
template class SacCore<double>;

}  // namespace rlrepro::algos
