#include "algos/common/critic_ensemble.hpp"

#include "algos/common/finite.hpp"
#include "core/error.hpp"
#include "optim/target_update.hpp"

namespace rlrepro::algos {

template <typename T>
CriticEnsemble<T>::CriticEnsemble(const Config& config, int obs_dim, int action_dim, int max_batch, Rng& init_rng)
    : c_(config) {
  if (c_.count < 1) fail("critic ensemble: needs at least one critic, got ", c_.count);
  if (c_.keys == CriticKeys::Single && c_.count != 1) fail("critic ensemble: single-critic keys with ", c_.count, " critics");
  if (max_batch <= 0) fail("critic ensemble: max_batch must be positive, got ", max_batch);
  for (int l = 0; l < c_.count; ++l) {
    q_.emplace_back(obs_dim, action_dim, c_.hidden, init_rng);
    opt_.emplace_back(q_.back().net().param_count(), optim::AdamConfig{.lr = c_.lr});
  }
  if (c_.targets) q_target_ = q_;  // targets start as copies
  // Named once here: check_parameters runs after every update and must not build strings.
  for (int l = 0; l < c_.count; ++l)
    names_.push_back(c_.keys == CriticKeys::Single ? std::string("critic parameters") : cat("critic ", l + 1, " parameters"));
  for (int l = 0; l < c_.count; ++l) {
    pass_.push_back(q_[l].make_pass(max_batch));
    if (c_.targets) target_pass_.push_back(q_target_[l].make_pass(max_batch));
    q_sa_.push_back(nn::RowVec<T>::Zero(max_batch));
    target_values_.push_back(nn::RowVec<T>::Zero(c_.targets ? max_batch : 0));
  }
  if (c_.count > 1) subset_pass_ = q_[0].make_pass(max_batch);
  argmin_.assign(max_batch, 0);
  columns_.assign(max_batch, 0);
  dq_ = dq_subset_ = nn::RowVec<T>::Zero(max_batch);
  daction_l_ = nn::Mat<T>::Zero(action_dim, max_batch);
}

template <typename T>
void CriticEnsemble<T>::min_q(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, nn::RowVec<T>& min_q) {
  const Eigen::Index B = obs.cols();
  for (size_t l = 0; l < q_.size(); ++l) {
    const auto q = q_[l].forward(obs, action, pass_[l]);
    for (Eigen::Index b = 0; b < B; ++b) {
      if (l == 0 || q(0, b) < min_q(b)) {
        min_q(b) = q(0, b);
        argmin_[b] = static_cast<int>(l);
      }
    }
  }
  min_batch_ = static_cast<int>(B);
}

template <typename T>
void CriticEnsemble<T>::min_target_q(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action,
                                     nn::RowVec<T>& min_q) {
  if (!c_.targets) fail("critic ensemble: min_target_q without target critics");
  const Eigen::Index B = obs.cols();
  min_batch_ = 0;  // argmin_ now describes the targets: no action gradient until the next min_q
  for (size_t l = 0; l < q_target_.size(); ++l) {
    const auto q = q_target_[l].forward(obs, action, target_pass_[l]);
    target_values_[l].head(B) = q;
    for (Eigen::Index b = 0; b < B; ++b) {
      if (l == 0 || q(0, b) < min_q(b)) {
        min_q(b) = q(0, b);
        argmin_[b] = static_cast<int>(l);
      }
    }
  }
}

template <typename T>
void CriticEnsemble<T>::min_action_gradient(T scale, nn::MatRef<T> da) {
  const Eigen::Index B = da.cols();
  if (B != min_batch_)
    fail("critic ensemble: min_action_gradient on ", B, " columns, but the last min_q (since overwritten by a TD loss "
         "or a target minimum, if 0) was on ", min_batch_);
  if (q_.size() == 1) {
    dq_.head(B).setConstant(scale);
    q_[0].action_gradient(pass_[0], dq_.head(B), da);
    return;
  }
  da.setZero();
  for (size_t l = 0; l < q_.size(); ++l) {
    int n = 0;
    for (Eigen::Index i = 0; i < B; ++i)
      if (argmin_[i] == int(l)) columns_[n++] = int(i);
    if (n == 0) continue;
    q_[l].gather_columns(pass_[l], columns_.data(), n, subset_pass_);
    dq_subset_.head(n).setConstant(scale);
    q_[l].action_gradient(subset_pass_, dq_subset_.head(n), daction_l_.leftCols(n));
    for (int j = 0; j < n; ++j) da.col(columns_[j]) = daction_l_.col(j);
  }
}

// One loop for both forms; the unweighted one keeps its expressions free of the weight (not w = 1),
// so no algorithm's rounding changes.
template <typename T>
template <bool Weighted>
T CriticEnsemble<T>::td_loss(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, const nn::RowVec<T>& y,
                             const nn::ConstWeightsRef<T>* weight) {
  const Eigen::Index B = obs.cols();
  min_batch_ = 0;  // the passes now hold (s, a) from replay: no action gradient until the next min_q
  T total = T(0);
  for (size_t l = 0; l < q_.size(); ++l) {
    q_[l].net().zero_grad();
    const auto q = q_[l].forward(obs, action, pass_[l]);
    T loss = T(0);
    for (Eigen::Index i = 0; i < B; ++i) {
      const T delta = q(0, i) - y(i);
      if constexpr (Weighted) {
        loss += (*weight)(i) * T(0.5) * delta * delta;
        dq_(i) = (*weight)(i) * delta / T(B);
      } else {
        loss += T(0.5) * delta * delta;
        dq_(i) = delta / T(B);
      }
      q_sa_[l](i) = q(0, i);
    }
    q_[l].backward_params(pass_[l], dq_.head(B));
    total += loss / T(B);
  }
  return total;
}

template <typename T>
T CriticEnsemble<T>::td_loss_and_grad(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action,
                                      const nn::RowVec<T>& y) {
  return td_loss<false>(obs, action, y, nullptr);
}

template <typename T>
T CriticEnsemble<T>::td_loss_and_grad(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action,
                                      const nn::RowVec<T>& y, const nn::ConstWeightsRef<T>& weight) {
  return td_loss<true>(obs, action, y, &weight);
}

template <typename T>
double CriticEnsemble<T>::q_sa_mean(Eigen::Index B) const {
  double sum = 0;
  for (Eigen::Index i = 0; i < B; ++i)
    for (size_t l = 0; l < q_.size(); ++l) sum += double(q_sa_[l](i));
  return sum / double(B * Eigen::Index(q_.size()));
}

template <typename T>
void CriticEnsemble<T>::step() {
  for (size_t l = 0; l < q_.size(); ++l) opt_[l].step(q_[l].net().params(), q_[l].net().grads());
}

template <typename T>
void CriticEnsemble<T>::soft_update_targets(double tau) {
  for (size_t l = 0; l < q_target_.size(); ++l) optim::soft_update(q_target_[l].net().params(), q_[l].net().params(), tau);
}

template <typename T>
void CriticEnsemble<T>::check_parameters() const {
  for (size_t l = 0; l < q_.size(); ++l) require_all_finite(q_[l].net().params(), names_[l].c_str());
}

template <typename T>
void CriticEnsemble<T>::add_forward_cost(int B, UpdateCost& c, bool targets) const {
  for (const auto& q : targets ? q_target_ : q_) add_forward(q.net(), B, c);
}

template <typename T>
void CriticEnsemble<T>::add_td_cost(int B, UpdateCost& c) const {
  for (const auto& q : q_) {
    add_forward(q.net(), B, c);
    add_backward(q.net(), B, true, 0, c);
  }
}

template <typename T>
void CriticEnsemble<T>::add_action_gradient_cost(int B, UpdateCost& c) const {
  add_backward(q_[0].net(), B, false, q_[0].action_dim(), c);
}

template <typename T>
std::string CriticEnsemble<T>::key(const std::string& prefix, int l) const {
  return c_.keys == CriticKeys::Single ? prefix + "q" : cat(prefix, "q", l);
}

template <typename T>
void CriticEnsemble<T>::save(ArchiveWriter& w, const std::string& p) const {
  for (size_t l = 0; l < q_.size(); ++l) {
    const std::string k = key(p, int(l));
    q_[l].save(w, k + ".");
    opt_[l].save(w, k + "_opt");
    if (c_.targets) q_target_[l].save(w, k + "_target.");
  }
}

template <typename T>
void CriticEnsemble<T>::load(const ArchiveReader& r, const std::string& p) {
  for (size_t l = 0; l < q_.size(); ++l) {
    const std::string k = key(p, int(l));
    q_[l].load(r, k + ".");
    opt_[l].load(r, k + "_opt");
    if (c_.targets) q_target_[l].load(r, k + "_target.");
  }
}

template class CriticEnsemble<float>;
template class CriticEnsemble<double>;

}  // namespace rlrepro::algos
