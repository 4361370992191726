#pragma once
// L Q-critics trained on one TD target, with their Adam optimisers, workspaces and (optionally)
// Polyak target copies: SAC's twin critics (v1 and v2), EAC's and SPAC's critics. What the three
// algorithms share is here once:
//   - the minimum over critics, min_l Q_l(s, a), and which critic is each sample's minimum;
//   - the actor's gradient through that minimum: each sample's gradient passes through its minimum
//     critic alone (the min's subgradient), so each critic backpropagates only its own samples;
//   - the TD loss sum_l mean_b w_b 1/2 (Q_l(s_b, a_b) - y_b)^2 and its gradients;
//   - stepping, target updates, finiteness checks, checkpoints.
// The targets y are the algorithm's (each core computes its own). No allocation after construction.
#include <string>
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "algos/common/q_critic.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

// Checkpoint keys: "q0.", "q0_opt", "q0_target." ... (SAC, EAC), or "q.", "q_opt" for an algorithm
// that has always had a single critic (SPAC), so existing checkpoints keep loading.
enum class CriticKeys { Indexed, Single };

template <typename T>
class CriticEnsemble {
 public:
  struct Config {
    int count = 2;
    std::vector<int> hidden;
    double lr = 3e-4;
    bool targets = false;  // Polyak copies Qbar_l (SAC v2); V-based algorithms bootstrap from Vbar instead
    CriticKeys keys = CriticKeys::Indexed;
  };

  CriticEnsemble() = default;
  // The critics draw their initial weights from init_rng in order l = 0, 1, ...
  CriticEnsemble(const Config& config, int obs_dim, int action_dim, int max_batch, Rng& init_rng);

  int size() const { return static_cast<int>(q_.size()); }
  QCritic<T>& critic(int l) { return q_[l]; }
  const QCritic<T>& critic(int l) const { return q_[l]; }
  QCritic<T>& target(int l) { return q_target_[l]; }
  const QCritic<T>& target(int l) const { return q_target_[l]; }

  // min_l Q_l(obs, action) into min_q (first B entries) and the minimising l into argmin(); the
  // passes are kept for min_action_gradient.
  void min_q(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, nn::RowVec<T>& min_q);
  // The same over the target critics; each Qbar_l(obs, action) is kept in target_values(l).
  void min_target_q(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, nn::RowVec<T>& min_q);
  const nn::RowVec<T>& target_values(int l) const { return target_values_[l]; }
  int argmin(Eigen::Index b) const { return argmin_[b]; }

  // d/d(action) of scale * sum_b min_l Q_l(s_b, a_b) at the last min_q, into da (action_dim x B),
  // through each sample's minimum critic; the critics' parameter gradients untouched.
  void min_action_gradient(T scale, nn::MatRef<T> da);

  // Zeroes the critics' gradients, then sum_l mean_b 1/2 w_b (Q_l(s_b, a_b) - y_b)^2 with its
  // gradients (w = 1 without weights). Q_l(s_b, a_b) is kept in q_sa(l).
  T td_loss_and_grad(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, const nn::RowVec<T>& y);
  T td_loss_and_grad(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, const nn::RowVec<T>& y,
                     const nn::ConstWeightsRef<T>& weight);
  const nn::RowVec<T>& q_sa(int l) const { return q_sa_[l]; }
  // mean over critics and the first B samples of Q_l(s, a), from the last TD loss.
  double q_sa_mean(Eigen::Index B) const;

  void step();                      // one Adam step of every critic
  void soft_update_targets(double tau);
  void check_parameters() const;    // "critic 1 parameters", ... (or "critic parameters" for a single-key critic)

  // The GEMMs: forward of every critic (or target) on B columns; the TD loss (each critic's forward
  // and backward); the action-gradient pass (the critics' passes cover B columns together: one pass of B).
  void add_forward_cost(int B, UpdateCost& c, bool targets = false) const;
  void add_td_cost(int B, UpdateCost& c) const;
  void add_action_gradient_cost(int B, UpdateCost& c) const;

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  std::string key(const std::string& prefix, int l) const;
  template <bool Weighted>
  T td_loss(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, const nn::RowVec<T>& y,
            const nn::ConstWeightsRef<T>* weight);

  Config c_;
  std::vector<QCritic<T>> q_, q_target_;
  std::vector<optim::Adam<T>> opt_;
  std::vector<typename QCritic<T>::Pass> pass_, target_pass_;
  typename QCritic<T>::Pass subset_pass_;  // the samples where one critic is the minimum
  std::vector<nn::RowVec<T>> q_sa_, target_values_;
  std::vector<int> argmin_, columns_;
  nn::RowVec<T> dq_, dq_subset_;
  nn::Mat<T> daction_l_;
  int min_batch_ = 0;  // columns of the last min_q
  std::vector<std::string> names_;  // of each critic's parameters in a divergence error
};

extern template class CriticEnsemble<float>;
extern template class CriticEnsemble<double>;

}  // namespace rlrepro::algos
