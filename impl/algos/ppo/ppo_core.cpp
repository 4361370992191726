#include "algos/ppo/ppo_core.hpp"

#include <cmath>

#include "algos/common/finite.hpp"
#include "algos/ppo/clipped_surrogate.hpp"
#include "nn/init.hpp"
#include "optim/grad_clip.hpp"

namespace rlrepro::algos {

namespace {

optim::AdamConfig adam_config(const PpoSettings& s) {
  optim::AdamConfig c;
  c.lr = s.lr;
  c.eps = s.adam_eps;
  return c;
}

template <typename T>
nn::Sequential<T> make_net(const PpoSettings& s, int in, int out, double head_gain, Rng& rng) {
  nn::Sequential<T> net = nn::make_mlp<T>(in, s.hidden, out, nn::parse_activation(s.activation));
  if (s.init == "orthogonal") {
    // Baselines / SB3: sqrt(2) on hidden layers, 0.01 on the policy head, 1 on the value head.
    std::vector<double> gains(s.hidden.size(), std::sqrt(2.0));
    gains.push_back(head_gain);
    nn::init_orthogonal(net, rng, gains);
  } else {
    nn::init_pytorch_default(net, rng);
  }
  return net;
}

}  // namespace

template <typename T>
PpoCore<T>::PpoCore(const PpoSettings& settings, int obs_dim, int action_dim, int action_count, int max_batch,
                    Rng& init_rng)
    : s_(settings), obs_dim_(obs_dim), action_dim_(action_count > 0 ? 1 : action_dim), action_count_(action_count),
      max_batch_(max_batch),
      pi_(make_net<T>(settings, obs_dim, action_count > 0 ? action_count : action_dim, 0.01, init_rng)),
      v_(make_net<T>(settings, obs_dim, 1, 1.0, init_rng)),
      log_std_(nn::Vec<T>::Constant(action_dim_, T(settings.log_std_init))),
      log_std_grad_(nn::Vec<T>::Zero(action_dim_)),
      pi_opt_(pi_.param_count(), adam_config(settings)),
      log_std_opt_(action_dim_, adam_config(settings)),
      v_opt_(v_.param_count(), adam_config(settings)),
      pi_ws_(pi_.make_workspace(max_batch)), v_ws_(v_.make_workspace(max_batch)),
      pi_act_ws_(pi_.make_workspace(1)), v_act_ws_(v_.make_workspace(1)),
      gauss_(action_dim_), cat_(action_count > 0 ? action_count : 1) {
  if (obs_dim <= 0) fail("ppo: observation dimension must be positive, got ", obs_dim);
  if (action_count <= 0 && action_dim <= 0) fail("ppo: action dimension must be positive, got ", action_dim);
  const int head = pi_.output_dim();
  logp_ = dlogp_ = adv_ = entropy_ = dentropy_ = dvalue_ = nn::RowVec<T>::Zero(max_batch);
  dhead_ = dhead_entropy_ = nn::Mat<T>::Zero(head, max_batch);
  dlog_std_col_ = dlog_std_entropy_col_ = nn::Mat<T>::Zero(action_dim_, 1);
  action_index_ = dist::IndexRow::Zero(max_batch);
  eps1_ = act1_ = nn::Mat<T>::Zero(action_dim_, 1);
  logp1_ = uniform1_ = nn::RowVec<T>::Zero(1);
  index1_ = dist::IndexRow::Zero(1);
}

template <typename T>
void PpoCore<T>::sample(const nn::ConstMatRef<T>& obs, Rng& rng, Eigen::Ref<nn::Vec<T>> action, T& logp, T& value) {
  const auto head = pi_.forward(obs, pi_act_ws_);
  if (discrete()) {
    uniform1_(0) = static_cast<T>(rng.uniform());
    cat_.sample(head, uniform1_, index1_);
    cat_.log_prob(head, index1_, logp1_);
    action(0) = static_cast<T>(index1_(0));
  } else {
    for (int i = 0; i < action_dim_; ++i) eps1_(i, 0) = static_cast<T>(rng.normal());
    const Eigen::Map<const nn::Mat<T>> ls(log_std_.data(), action_dim_, 1);
    gauss_.sample(head, ls, eps1_, act1_);
    // log p of the stored action, by the formula the update uses, so the first ratio is 1.
    gauss_.log_prob(head, ls, act1_, logp1_);
    action = act1_.col(0);
  }
  logp = logp1_(0);
  value = v_.forward(obs, v_act_ws_)(0, 0);
}

template <typename T>
void PpoCore<T>::deterministic(const nn::ConstMatRef<T>& obs, Eigen::Ref<nn::Vec<T>> action) {
  const auto head = pi_.forward(obs, pi_act_ws_);
  if (discrete()) {
    cat_.mode(head, index1_);
    action(0) = static_cast<T>(index1_(0));
  } else {
    action = head.col(0);
  }
}

template <typename T>
T PpoCore<T>::value(const nn::ConstMatRef<T>& obs) {
  return v_.forward(obs, v_act_ws_)(0, 0);
}

template <typename T>
T PpoCore<T>::loss_and_gradients(const PpoMinibatch<T>& mb, PpoLossStats& stats) {
  const int B = static_cast<int>(mb.obs.cols());
  if (B < 1 || B > max_batch_) fail("ppo: minibatch of ", B, " samples, the core holds at most ", max_batch_);
  pi_.zero_grad();
  v_.zero_grad();
  log_std_grad_.setZero();

  // Advantages, normalised per minibatch (SB3: unbiased std, skipped for a single sample).
  T mean_adv = 0;
  for (int i = 0; i < B; ++i) mean_adv += mb.advantages(i);
  mean_adv /= T(B);
  if (s_.normalize_advantage && B > 1) {
    T ss = 0;
    for (int i = 0; i < B; ++i) ss += (mb.advantages(i) - mean_adv) * (mb.advantages(i) - mean_adv);
    const T std_adv = std::sqrt(ss / T(B - 1));
    for (int i = 0; i < B; ++i) adv_(i) = (mb.advantages(i) - mean_adv) / (std_adv + T(1e-8));
  } else {
    for (int i = 0; i < B; ++i) adv_(i) = mb.advantages(i);
  }

  // Policy: log-probabilities of the stored actions under the current policy.
  const auto head = pi_.forward(mb.obs, pi_ws_);
  const Eigen::Map<const nn::Mat<T>> ls(log_std_.data(), action_dim_, 1);
  auto logp = logp_.leftCols(B);
  if (discrete()) {
    for (int i = 0; i < B; ++i) action_index_(i) = static_cast<int>(std::lround(static_cast<double>(mb.actions(0, i))));
    cat_.log_prob(head, action_index_.leftCols(B), logp);
  } else {
    gauss_.log_prob(head, ls, mb.actions, logp);
  }

  const T eps = static_cast<T>(s_.clip_range);
  const T inv_b = T(1) / T(B);
  double objective = 0, kl = 0, clipped = 0;
  for (int i = 0; i < B; ++i) {
    const T log_ratio = logp(i) - mb.old_logp(i);
    const T ratio = std::exp(log_ratio);
    const SurrogateValue<T> sv = clipped_surrogate(ratio, adv_(i), eps);
    objective += sv.objective;
    dlogp_(i) = -inv_b * sv.d_ratio * ratio;  // d L_pi / d log pi = -(1/B) dJ/dr * r
    kl += (ratio - T(1)) - log_ratio;          // the low-variance estimator SB3 logs
    if (std::abs(ratio - T(1)) > eps) clipped += 1;
  }
  const double policy_loss = -objective / B;

  // Entropy bonus: L gets -ent_coef * mean H.
  auto entropy = entropy_.leftCols(B);
  auto dentropy = dentropy_.leftCols(B);
  dentropy.setConstant(-static_cast<T>(s_.ent_coef) * inv_b);
  auto dhead = dhead_.leftCols(B);
  if (discrete()) {
    cat_.log_prob_backward(head, action_index_.leftCols(B), dlogp_.leftCols(B), dhead);
    cat_.entropy(head, entropy);
    cat_.entropy_backward(head, dentropy, dhead_entropy_.leftCols(B));
    dhead += dhead_entropy_.leftCols(B);
  } else {
    gauss_.log_prob_backward(head, ls, mb.actions, dlogp_.leftCols(B), dhead, dlog_std_col_);
    gauss_.entropy(ls, entropy);
    gauss_.entropy_backward(ls, dentropy, dlog_std_entropy_col_);
    log_std_grad_ = dlog_std_col_.col(0) + dlog_std_entropy_col_.col(0);
  }
  double mean_entropy = 0;
  for (int i = 0; i < B; ++i) mean_entropy += entropy(i);
  mean_entropy /= B;
  pi_.backward(pi_ws_, dhead);

  // Value: (optionally clipped) MSE to the lambda-returns.
  const auto v = v_.forward(mb.obs, v_ws_);
  const T clip_vf = static_cast<T>(s_.clip_range_vf);
  const T vf = static_cast<T>(s_.vf_coef);
  double value_loss = 0;
  for (int i = 0; i < B; ++i) {
    T pred = v(0, i);
    T pass = 1;
    if (clip_vf > 0) {
      const T diff = v(0, i) - mb.old_values(i);
      const T clamped = std::clamp(diff, -clip_vf, clip_vf);
      pred = mb.old_values(i) + clamped;
      pass = (diff >= -clip_vf && diff <= clip_vf) ? T(1) : T(0);
    }
    const T err = pred - mb.returns(i);
    value_loss += static_cast<double>(err) * err;
    dvalue_(i) = vf * T(2) * inv_b * err * pass;
  }
  value_loss /= B;
  v_.backward(v_ws_, dvalue_.leftCols(B));

  stats.policy_loss = policy_loss;
  stats.value_loss = value_loss;
  stats.entropy = mean_entropy;
  stats.approx_kl = kl / B;
  stats.clip_fraction = clipped / B;
  stats.loss = policy_loss - s_.ent_coef * mean_entropy + s_.vf_coef * value_loss;
  return static_cast<T>(stats.loss);
}

template <typename T>
double PpoCore<T>::apply_gradients() {
  double norm;
  if (s_.max_grad_norm > 0)
    norm = optim::clip_grad_norm(s_.max_grad_norm, pi_.grads(), log_std_grad_, v_.grads());
  else
    norm = optim::global_grad_norm(pi_.grads(), log_std_grad_, v_.grads());
  require_finite(norm, "ppo gradient norm");
  pi_opt_.step(pi_.params(), pi_.grads());
  if (!discrete()) log_std_opt_.step(log_std_, log_std_grad_);
  v_opt_.step(v_.params(), v_.grads());
  require_all_finite(pi_.params(), "ppo policy parameters");
  require_all_finite(log_std_, "ppo log-std");
  require_all_finite(v_.params(), "ppo value parameters");
  return norm;
}

template <typename T>
UpdateCost PpoCore<T>::update_cost(int batch) const {
  UpdateCost c;
  add_forward(pi_, batch, c);
  add_backward(pi_, batch, true, 0, c);
  add_forward(v_, batch, c);
  add_backward(v_, batch, true, 0, c);
  return c;
}

template <typename T>
void PpoCore<T>::save(ArchiveWriter& w, const std::string& prefix) const {
  pi_.save(w, prefix + "pi.");
  v_.save(w, prefix + "v.");
  w.put_array(prefix + "log_std", log_std_.data(), {static_cast<int64_t>(log_std_.size())});
  pi_opt_.save(w, prefix + "pi_opt");
  log_std_opt_.save(w, prefix + "log_std_opt");
  v_opt_.save(w, prefix + "v_opt");
}

template <typename T>
void PpoCore<T>::load(const ArchiveReader& r, const std::string& prefix) {
  pi_.load(r, prefix + "pi.");
  v_.load(r, prefix + "v.");
  r.get_array(prefix + "log_std", log_std_.data(), {static_cast<int64_t>(log_std_.size())});
  pi_opt_.load(r, prefix + "pi_opt");
  log_std_opt_.load(r, prefix + "log_std_opt");
  v_opt_.load(r, prefix + "v_opt");
}

template class PpoCore<float>;
template class PpoCore<double>;

}  // namespace rlrepro::algos
