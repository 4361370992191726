#include "algos/dqn/dqn_core.hpp"

#include "algos/common/finite.hpp"
#include "algos/dqn/dqn_settings.hpp"
#include "core/error.hpp"
#include "nn/loss.hpp"
#include "optim/adam.hpp"
#include "optim/grad_clip.hpp"
#include "optim/rmsprop.hpp"
#include "optim/target_update.hpp"

namespace rlrepro::algos {

namespace {

template <typename T>
std::unique_ptr<optim::Optimizer<T>> make_optimizer(const DqnSettings& s, Eigen::Index size) {
  if (s.optimizer == "rmsprop") {
    optim::RmspropConfig c;
    c.lr = s.lr;
    c.alpha = s.rmsprop_alpha;
    c.eps = s.rmsprop_eps;
    c.momentum = s.rmsprop_momentum;
    c.centered = s.rmsprop_centered;
    optim::validate(c, "dqn rmsprop");
    return std::make_unique<optim::Rmsprop<T>>(size, c);
  }
  optim::AdamConfig c;
  c.lr = s.lr;
  c.eps = s.adam_eps;
  optim::validate(c, "dqn adam");
  return std::make_unique<optim::Adam<T>>(size, c);
}

}  // namespace

template <typename T>
DqnCore<T>::DqnCore(const DqnSettings& s, const QNetworkSpec& net, int max_batch, Rng& init_rng)
    : double_q_(s.double_q), gamma_(s.gamma), beta_(s.smooth_l1_beta), max_grad_norm_(s.max_grad_norm),
      max_batch_(max_batch), online_(net), target_(net) {
  online_.init(init_rng);
  sync_target();
  optimizer_ = make_optimizer<T>(s, online_.net().param_count());
  pass_ = online_.make_pass(max_batch);
  next_online_pass_ = online_.make_pass(max_batch);
  next_target_pass_ = target_.make_pass(max_batch);
  y_ = nn::Mat<T>::Zero(1, max_batch);
  pred_ = nn::Mat<T>::Zero(1, max_batch);
  dpred_ = nn::Mat<T>::Zero(1, max_batch);
  dq_ = nn::Mat<T>::Zero(net.n_actions, max_batch);
}

template <typename T>
void DqnCore<T>::compute_targets(const DqnBatch<T>& b) {
  const Eigen::Index B = b.next_obs.cols();
  if (B > max_batch_ || b.reward.cols() != B || b.terminated.cols() != B)
    fail("dqn: batch of ", B, " next states, ", b.reward.cols(), " rewards, ", b.terminated.cols(),
         " terminal flags (maximum batch ", max_batch_, ")");
  const auto q_target = target_.forward(b.next_obs, next_target_pass_);
  if (double_q_) {
    const auto q_online = online_.forward(b.next_obs, next_online_pass_);
    for (Eigen::Index j = 0; j < B; ++j) {
      Eigen::Index a = 0;
      q_online.col(j).maxCoeff(&a);
      y_(0, j) = b.reward(j) + T(gamma_) * (T(1) - b.terminated(j)) * q_target(a, j);
    }
  } else {
    for (Eigen::Index j = 0; j < B; ++j)
      y_(0, j) = b.reward(j) + T(gamma_) * (T(1) - b.terminated(j)) * q_target.col(j).maxCoeff();
  }
}

template <typename T>
double DqnCore<T>::loss_and_gradient(const DqnBatch<T>& b, DqnUpdateStats* stats) {
  const Eigen::Index B = b.obs.cols();
  if (b.action.rows() != 1 || b.action.cols() != B || b.next_obs.cols() != B)
    fail("dqn: batch of ", B, " states, ", b.action.cols(), " actions, ", b.next_obs.cols(), " next states");
  compute_targets(b);
  const auto q = online_.forward(b.obs, pass_);
  const int nA = online_.n_actions();
  for (Eigen::Index j = 0; j < B; ++j) {
    const int a = static_cast<int>(b.action(0, j));
    if (a < 0 || a >= nA || T(a) != b.action(0, j))
      fail("dqn: action ", b.action(0, j), " in batch column ", j, " is not an index in [0, ", nA, ")");
    pred_(0, j) = q(a, j);
  }
  const double loss =
      nn::smooth_l1_loss<T>(pred_.leftCols(B), y_.leftCols(B), dpred_.leftCols(B), static_cast<T>(beta_));
  // Only the taken action's Q receives the loss gradient.
  dq_.leftCols(B).setZero();
  for (Eigen::Index j = 0; j < B; ++j) dq_(static_cast<int>(b.action(0, j)), j) = dpred_(0, j);
  online_.net().zero_grad();
  online_.backward(pass_, dq_.leftCols(B));
  if (stats) {
    stats->loss = loss;
    stats->q_mean = static_cast<double>(pred_.leftCols(B).mean());
    stats->target_mean = static_cast<double>(y_.leftCols(B).mean());
  }
  return loss;
}

template <typename T>
void DqnCore<T>::update(const DqnBatch<T>& b, DqnUpdateStats& stats) {
  loss_and_gradient(b, &stats);
  require_finite(stats.loss, "dqn loss");
  auto& grads = online_.net().grads();
  stats.grad_norm = max_grad_norm_ > 0 ? optim::clip_grad_norm(max_grad_norm_, grads) : optim::global_grad_norm(grads);
  optimizer_->step(online_.net().params(), grads);
  require_all_finite(online_.net().params(), "dqn online network parameters");
  ++updates_;
}

template <typename T>
void DqnCore<T>::sync_target() {
  optim::hard_update(target_.net().params(), online_.net().params());
}

template <typename T>
void DqnCore<T>::save(ArchiveWriter& w, const std::string& prefix) const {
  online_.net().save(w, prefix + "online.");
  target_.net().save(w, prefix + "target.");
  optimizer_->save(w, prefix + "optimizer");
  w.put_i64(prefix + "updates", updates_);
}

template <typename T>
void DqnCore<T>::load(const ArchiveReader& r, const std::string& prefix) {
  online_.net().load(r, prefix + "online.");
  target_.net().load(r, prefix + "target.");
  optimizer_->load(r, prefix + "optimizer");
  updates_ = r.get_i64(prefix + "updates");
}

template class DqnCore<float>;
template class DqnCore<double>;

}  // namespace rlrepro::algos
