#pragma once
// SAC's actor (also SPAC's and EAC's Gaussian one): an MLP obs -> [mean; raw log-std] (one Linear
// head of 2|A| outputs, as in Haarnoja's reference code, and equal to two Linear heads mu and
// log_std on the shared trunk as the PyTorch ports write it), log-std hard-clamped to [log_std_min, log_std_max] = [-20, 2] as in Haarnoja's
// reference code and the common PyTorch ports (pranz24, SpinningUp), and a tanh-squashed Gaussian
// on [-1, 1]^|A|. The caller maps [-1, 1] to the env's box (see action_scaling.hpp), so the entropy
// and the target entropy -|A| do not depend on the env's action units.
//
// One network, any number of Passes (a pass holds a workspace and every per-sample quantity of one
// forward), so the policy can act on one observation, sample on s and on s' of a batch, and
// backpropagate through the pass it chooses. Nothing allocates once a pass exists.
#include <vector>

#include "core/archive.hpp"
#include "core/rng.hpp"
#include "distributions/tanh_gaussian.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::algos {

template <typename T>
class SquashedGaussianPolicy {
 public:
  struct Pass {
    typename nn::Sequential<T>::Workspace ws;
    nn::Mat<T> mean, log_std, eps, pre_tanh, tanh_u, action;  // action_dim x max_batch
    nn::RowVec<T> logp;                               // 1 x max_batch
    nn::Mat<T> dhead;                                 // 2 action_dim x max_batch
    int batch = 0;
  };

  SquashedGaussianPolicy() = default;
  SquashedGaussianPolicy(int obs_dim, int action_dim, const std::vector<int>& hidden, Rng& init_rng,
                         T log_std_min = T(-20), T log_std_max = T(2));

  int obs_dim() const { return net_.input_dim(); }
  int action_dim() const { return action_dim_; }
  nn::Sequential<T>& net() { return net_; }
  const nn::Sequential<T>& net() const { return net_; }
  T log_std_min() const { return log_std_min_; }
  T log_std_max() const { return log_std_max_; }

  Pass make_pass(int max_batch) const;
  // Reparameterised sample for obs (obs_dim x B): eps drawn from rng column by column; fills
  // pass.action (in [-1, 1]), pass.logp, pass.pre_tanh and its tanh (first B columns).
  void sample(const nn::ConstMatRef<T>& obs, Rng& rng, Pass& pass) const;
  // Same with eps given (tests, finite differences).
  void sample_with_noise(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& eps, Pass& pass) const;
  // tanh(mean): the evaluation action, into pass.action.
  void deterministic(const nn::ConstMatRef<T>& obs, Pass& pass) const;
  // Path derivative (eps fixed) of a loss L(action, logp) of the pass's last sample: accumulates
  // dL/dphi into the network's gradients. dL_daction: action_dim x B; dL_dlogp: 1 x B.
  void backward(Pass& pass, const nn::ConstMatRef<T>& dL_daction, const nn::ConstMatRef<T>& dL_dlogp);

  void save(ArchiveWriter& w, const std::string& prefix) const { net_.save(w, prefix); }
  void load(const ArchiveReader& r, const std::string& prefix) { net_.load(r, prefix); }

 private:
  void forward_head(const nn::ConstMatRef<T>& obs, Pass& pass) const;
  int action_dim_ = 0;
  T log_std_min_ = T(-20), log_std_max_ = T(2);
  nn::Sequential<T> net_;
  dist::TanhGaussian<T> dist_{1};
};

extern template class SquashedGaussianPolicy<float>;
extern template class SquashedGaussianPolicy<double>;

}  // namespace rlrepro::algos
