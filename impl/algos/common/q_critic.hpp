#pragma once
// A Q-function on concat(obs, action) -> 1, the critic of SAC, TD3, DDPG, SPAC and EAC. The network
// is shared by any number of passes; each Pass owns a workspace (whose input buffer holds the
// concatenation [obs; action]), so the same critic can be evaluated on (s, a) from replay and on
// (s, pi(s)) for the actor without one overwriting the other.
//
// Two backward routes: backward_params (the critic's own TD loss: accumulates dL/dtheta) and
// action_gradient (the actor's loss through the critic: dL/d(action) only, the critic's gradient
// buffer untouched). Neither allocates once the pass exists.
#include <vector>

#include "core/archive.hpp"
#include "core/rng.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::algos {

template <typename T>
class QCritic {
 public:
  struct Pass {
    typename nn::Sequential<T>::Workspace ws;  // ws.input: [obs; action], (obs_dim + action_dim) x max_batch
    int batch = 0;
  };

  QCritic() = default;
  // hidden: sizes of the ReLU hidden layers (the papers' 256-256); PyTorch's default init.
  QCritic(int obs_dim, int action_dim, const std::vector<int>& hidden, Rng& init_rng);

  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }
  nn::Sequential<T>& net() { return net_; }
  const nn::Sequential<T>& net() const { return net_; }

  Pass make_pass(int max_batch) const;
  // Q(s, a) as a 1 x B block inside the pass. obs: obs_dim x B, action: action_dim x B.
  Eigen::Block<nn::Mat<T>> forward(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action, Pass& pass) const;
  // dL/dtheta += from dL/dQ (1 x B) of the pass's last forward.
  void backward_params(Pass& pass, const nn::ConstMatRef<T>& dq);
  // dL/d(action) (action_dim x B) from dL/dQ; parameter gradients untouched.
  void action_gradient(Pass& pass, const nn::ConstMatRef<T>& dq, nn::MatRef<T> daction) const;
  // Copies the activations of columns `cols` of from's last forward into columns 0..n of `to`, as if
  // `to` had run forward on those samples alone: a backward over a subset of the batch (the samples
  // where this critic is the minimum of two) then costs only the subset's GEMMs. No allocation.
  void gather_columns(const Pass& from, const int* cols, int n, Pass& to) const;

  void save(ArchiveWriter& w, const std::string& prefix) const { net_.save(w, prefix); }
  void load(const ArchiveReader& r, const std::string& prefix) { net_.load(r, prefix); }

 private:
  int obs_dim_ = 0, action_dim_ = 0;
  nn::Sequential<T> net_;
};

extern template class QCritic<float>;
extern template class QCritic<double>;

}  // namespace rlrepro::algos
