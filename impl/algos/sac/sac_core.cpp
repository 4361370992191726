#include "algos/sac/sac_core.hpp"

#include <cmath>

#include "algos/common/finite.hpp"
#include "core/error.hpp"
#include "nn/init.hpp"
#include "optim/target_update.hpp"

namespace rlrepro::algos {

template <typename T>
SacCore<T>::SacCore(const SacSettings& settings, int obs_dim, int action_dim, int max_batch, Rng& init_rng)
    : s_(settings), obs_dim_(obs_dim), action_dim_(action_dim), max_batch_(max_batch),
      policy_((s_.validate(), obs_dim), action_dim, s_.hidden, init_rng, T(s_.log_std_min), T(s_.log_std_max)),
      policy_opt_(policy_.net().param_count(), optim::AdamConfig{.lr = s_.lr}),
      v_opt_(0, optim::AdamConfig{.lr = s_.lr}),
      alpha_opt_(1, optim::AdamConfig{.lr = s_.alpha_lr}) {
  if (max_batch <= 0) fail("sac: max_batch must be positive, got ", max_batch);
  const int critics = s_.twin_q ? 2 : 1;
  for (int l = 0; l < critics; ++l) {
    q_.emplace_back(obs_dim, action_dim, s_.hidden, init_rng);
    q_opt_.emplace_back(q_.back().net().param_count(), optim::AdamConfig{.lr = s_.lr});
  }
  if (s_.v1()) {
    v_ = nn::make_mlp<T>(obs_dim, s_.hidden, 1, nn::Activation::ReLU);
    nn::init_pytorch_default(v_, init_rng);
    v_target_ = v_;
    v_opt_ = optim::Adam<T>(v_.param_count(), optim::AdamConfig{.lr = s_.lr});
    v_ws_ = v_.make_workspace(max_batch);
    v_target_ws_ = v_target_.make_workspace(max_batch);
  } else {
    q_target_ = q_;  // Algorithm 1 line 1: targets start as copies
  }
  log_alpha_ = nn::Vec<T>::Constant(1, T(std::log(s_.auto_alpha ? s_.initial_alpha : std::max(s_.alpha, 1e-300))));
  log_alpha_grad_vec_ = nn::Vec<T>::Zero(1);

  pi_pass_ = policy_.make_pass(max_batch);
  next_pass_ = policy_.make_pass(max_batch);
  for (int l = 0; l < critics; ++l) {
    q_pass_.push_back(q_[l].make_pass(max_batch));
    if (!s_.v1()) q_target_pass_.push_back(q_target_[l].make_pass(max_batch));
    y_own_.push_back(nn::RowVec<T>::Zero(max_batch));
    q_sa_.push_back(nn::RowVec<T>::Zero(max_batch));
  }
  y_ = min_q_ = dq_ = dlogp_ = v_grad_ = nn::RowVec<T>::Zero(max_batch);
  argmin_.assign(max_batch, 0);
  columns_.assign(max_batch, 0);
  subset_pass_ = q_[0].make_pass(max_batch);
  dq_subset_ = nn::RowVec<T>::Constant(max_batch, T(0));
  daction_ = daction_l_ = nn::Mat<T>::Zero(action_dim, max_batch);
  priority_.assign(max_batch, 0.0);
}

template <typename T>
double SacCore<T>::alpha() const {
  return s_.auto_alpha ? std::exp(double(log_alpha_(0))) : s_.alpha;
}

template <typename T>
void SacCore<T>::min_over_critics(std::vector<typename QCritic<T>::Pass>& passes, const nn::ConstMatRef<T>& obs,
                                  const nn::ConstMatRef<T>& action, nn::RowVec<T>& min_q, bool target) {
  const Eigen::Index B = obs.cols();
  auto& nets = target ? q_target_ : q_;
  for (size_t l = 0; l < nets.size(); ++l) {
    const auto q = nets[l].forward(obs, action, passes[l]);
    if (target) y_own_[l].head(B) = q;  // Qbar_l(s', a'), turned into y_l by the caller
    for (Eigen::Index b = 0; b < B; ++b) {
      if (l == 0 || q(0, b) < min_q(b)) {
        min_q(b) = q(0, b);
        argmin_[b] = static_cast<int>(l);
      }
    }
  }
}

template <typename T>
void SacCore<T>::compute_q_target(const SacBatch<T>& b, Rng& noise) {
  if (s_.v1()) fail("sac: compute_q_target is the v2 target; v1 uses compute_v1_q_target");
  const Eigen::Index B = b.obs.cols();
  policy_.sample(b.next_obs, noise, next_pass_);
  min_over_critics(q_target_pass_, b.next_obs, next_pass_.action.leftCols(B), min_q_, true);
  const T alpha = T(this->alpha()), gamma = T(s_.gamma);
  for (Eigen::Index i = 0; i < B; ++i) {
    const T bootstrap = gamma * (T(1) - b.terminated(i));
    const T entropy_term = alpha * next_pass_.logp(i);
    y_(i) = b.reward(i) + bootstrap * (min_q_(i) - entropy_term);
    for (auto& yl : y_own_) yl(i) = b.reward(i) + bootstrap * (yl(i) - entropy_term);
  }
}

template <typename T>
void SacCore<T>::compute_v1_q_target(const SacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const auto vbar = v_target_.forward(b.next_obs, v_target_ws_);
  const T gamma = T(s_.gamma);
  for (Eigen::Index i = 0; i < B; ++i) y_(i) = b.reward(i) + gamma * (T(1) - b.terminated(i)) * vbar(0, i);
  for (auto& yl : y_own_) yl.head(B) = y_.head(B);
}

template <typename T>
T SacCore<T>::critic_loss_and_grad(const SacBatch<T>& b) {
  const Eigen::Index B = b.obs.cols();
  const bool own = s_.per_td_target == PerTdTarget::PerCritic;
  T total = T(0);
  for (size_t l = 0; l < q_.size(); ++l) {
    q_[l].net().zero_grad();
    const auto q = q_[l].forward(b.obs, b.action, q_pass_[l]);
    T loss = T(0);
    for (Eigen::Index i = 0; i < B; ++i) {
      const T delta = q(0, i) - y_(i);
      loss += b.weight(i) * T(0.5) * delta * delta;
      dq_(i) = b.weight(i) * delta / T(B);
      q_sa_[l](i) = q(0, i);
    }
    q_[l].backward_params(q_pass_[l], dq_.head(B));
    total += loss / T(B);
  }
  const double critics = double(q_.size());
  for (Eigen::Index i = 0; i < B; ++i) {
    double p = 0;
    for (size_t l = 0; l < q_.size(); ++l) p += std::abs(double(q_sa_[l](i)) - double(own ? y_own_[l](i) : y_(i)));
    priority_[i] = p / critics;
  }
  return total;
}

template <typename T>
T SacCore<T>::actor_loss_and_grad(const SacBatch<T>& b, Rng& noise) {
  const Eigen::Index B = b.obs.cols();
  policy_.net().zero_grad();
  policy_.sample(b.obs, noise, pi_pass_);
  const auto action = pi_pass_.action.leftCols(B);
  min_over_critics(q_pass_, b.obs, action, min_q_, false);
  const T alpha = T(this->alpha());
  auto da = daction_.leftCols(B);
  da.setZero();
  if (q_.size() == 1) {
    dq_.head(B).setConstant(T(-1) / T(B));
    q_[0].action_gradient(q_pass_[0], dq_.head(B), da);
  } else {
    // dJ/dQ_l = -1/B where critic l is the minimum (the min's subgradient), 0 elsewhere: each sample's
    // gradient passes through one critic, so each critic backpropagates only its own samples.
    for (size_t l = 0; l < q_.size(); ++l) {
      int n = 0;
      for (Eigen::Index i = 0; i < B; ++i)
        if (argmin_[i] == int(l)) columns_[n++] = int(i);
      if (n == 0) continue;
      q_[l].gather_columns(q_pass_[l], columns_.data(), n, subset_pass_);
      dq_subset_.head(n).setConstant(T(-1) / T(B));
      q_[l].action_gradient(subset_pass_, dq_subset_.head(n), daction_l_.leftCols(n));
      for (int j = 0; j < n; ++j) da.col(columns_[j]) = daction_l_.col(j);
    }
  }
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
  const Eigen::Index B = b.obs.cols();
  v_.zero_grad();
  const auto v = v_.forward(b.obs, v_ws_);
  const T alpha = T(this->alpha());
  T loss = T(0);
  for (Eigen::Index i = 0; i < B; ++i) {
    const T target = min_q_(i) - alpha * pi_pass_.logp(i);  // pre-update critics and policy
    const T delta = v(0, i) - target;
    loss += T(0.5) * delta * delta;
    v_grad_(i) = delta / T(B);
  }
  v_.backward(v_ws_, v_grad_.head(B));
  return loss / T(B);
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
  static const char* names[] = {"critic 1 parameters", "critic 2 parameters"};
  for (size_t l = 0; l < q_.size(); ++l) require_all_finite(q_[l].net().params(), names[l]);
  if (s_.v1()) require_all_finite(v_.params(), "value network parameters");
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
    for (size_t l = 0; l < q_.size(); ++l) q_opt_[l].step(q_[l].net().params(), q_[l].net().grads());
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
    v_opt_.step(v_.params(), v_.grads());
    for (size_t l = 0; l < q_.size(); ++l) q_opt_[l].step(q_[l].net().params(), q_[l].net().grads());
  }
  st.alpha_loss = 0;
  if (s_.auto_alpha) {
    st.alpha_loss = double(alpha_loss_and_grad());
    require_finite(st.alpha_loss, "alpha loss");
    alpha_opt_.step(log_alpha_, log_alpha_grad_vec_);
  }
  if (s_.v1()) {
    optim::soft_update(v_target_.params(), v_.params(), s_.tau);
  } else {
    for (size_t l = 0; l < q_.size(); ++l) optim::soft_update(q_target_[l].net().params(), q_[l].net().params(), s_.tau);
  }
  check_parameters();

  st.critic_loss = double(critic_loss);
  st.actor_loss = double(actor_loss);
  st.value_loss = double(value_loss);
  st.entropy = last_entropy_;
  double q_sum = 0, td_sum = 0, td_max = 0;
  for (Eigen::Index i = 0; i < B; ++i) {
    double td = 0;
    for (size_t l = 0; l < q_.size(); ++l) {
      q_sum += double(q_sa_[l](i));
      td += std::abs(double(q_sa_[l](i)) - double(y_(i)));
    }
    td /= double(q_.size());
    td_sum += td;
    td_max = std::max(td_max, td);
  }
  st.q_mean = q_sum / double(B * Eigen::Index(q_.size()));
  st.td_error_mean = td_sum / double(B);
  st.td_error_max = td_max;
}

template <typename T>
UpdateCost SacCore<T>::update_cost(int B) const {
  UpdateCost c;
  const auto& pi = policy_.net();
  if (!s_.v1()) {
    add_forward(pi, B, c);  // a' ~ pi(s')
    for (const auto& q : q_target_) add_forward(q.net(), B, c);
    for (const auto& q : q_) {
      add_forward(q.net(), B, c);
      add_backward(q.net(), B, true, 0, c);
    }
  }
  add_forward(pi, B, c);  // a~ ~ pi(s)
  for (const auto& q : q_) add_forward(q.net(), B, c);
  // dQ/da: each sample's gradient goes through the one critic that is its minimum, so the critics'
  // input-gradient passes cover B columns together (counted as one pass of B).
  add_backward(q_[0].net(), B, false, action_dim_, c);
  add_backward(pi, B, true, 0, c);
  if (s_.v1()) {
    add_forward(v_, B, c);
    add_backward(v_, B, true, 0, c);
    add_forward(v_target_, B, c);
    for (const auto& q : q_) {
      add_forward(q.net(), B, c);
      add_backward(q.net(), B, true, 0, c);
    }
  }
  return c;
}

template <typename T>
void SacCore<T>::save(ArchiveWriter& w, const std::string& p) const {
  policy_.save(w, p + "policy.");
  policy_opt_.save(w, p + "policy_opt");
  for (size_t l = 0; l < q_.size(); ++l) {
    q_[l].save(w, cat(p, "q", l, "."));
    q_opt_[l].save(w, cat(p, "q", l, "_opt"));
    if (!s_.v1()) q_target_[l].save(w, cat(p, "q", l, "_target."));
  }
  if (s_.v1()) {
    v_.save(w, p + "v.");
    v_target_.save(w, p + "v_target.");
    v_opt_.save(w, p + "v_opt");
  }
  w.put_array<T>(p + "log_alpha", log_alpha_.data(), {1});
  alpha_opt_.save(w, p + "alpha_opt");
}

template <typename T>
void SacCore<T>::load(const ArchiveReader& r, const std::string& p) {
  policy_.load(r, p + "policy.");
  policy_opt_.load(r, p + "policy_opt");
  for (size_t l = 0; l < q_.size(); ++l) {
    q_[l].load(r, cat(p, "q", l, "."));
    q_opt_[l].load(r, cat(p, "q", l, "_opt"));
    if (!s_.v1()) q_target_[l].load(r, cat(p, "q", l, "_target."));
  }
  if (s_.v1()) {
    v_.load(r, p + "v.");
    v_target_.load(r, p + "v_target.");
    v_opt_.load(r, p + "v_opt");
  }
  r.get_array<T>(p + "log_alpha", log_alpha_.data(), {1});
  alpha_opt_.load(r, p + "alpha_opt");
}

template class SacCore<float>;
template class SacCore<double>;

}  // namespace rlrepro::algos
