#pragma once
// The Q-network of the DQN family: a Sequential trunk whose last Linear layer is the head.
//   plain:   head = Q (nA rows);
//   dueling: head = [V; A] (1 + nA rows: the last FC layer split into a state-value and an
//            advantage stream) aggregated by nn::dueling_forward (mean-subtracted, Wang et al. 2016),
//            the same function the analytic dueling check uses.
// Image observations (shape C,H,W) get the MinAtar network (one conv, then the hidden FC layers);
// vector observations an MLP. Hidden activations are ReLU (Nature DQN, MinAtar, SB3).
#include <vector>

#include "core/rng.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::algos {

struct QNetworkSpec {
  std::vector<int> obs_shape;  // {dim} or {C, H, W}
  int n_actions = 0;
  std::vector<int> hidden = {128};
  int conv_channels = 16, conv_kernel = 3;
  bool dueling = false;
  bool image() const { return obs_shape.size() == 3; }
};

template <typename T>
class QNetwork {
 public:
  struct Pass {
    typename nn::Sequential<T>::Workspace ws;
    nn::Mat<T> head;   // head rows x max_batch: the trunk's output of the last forward
    nn::Mat<T> q;      // nA x max_batch
    nn::Mat<T> dhead;  // head rows x max_batch
  };

  explicit QNetwork(const QNetworkSpec& spec);

  const QNetworkSpec& spec() const { return spec_; }
  int n_actions() const { return spec_.n_actions; }
  int input_dim() const { return net_.input_dim(); }
  bool dueling() const { return spec_.dueling; }
  nn::Sequential<T>& net() { return net_; }
  const nn::Sequential<T>& net() const { return net_; }

  void init(Rng& rng);  // PyTorch's default initialisation (what all three sources use)
  Pass make_pass(int max_batch) const;
  // Q-values of the columns of x into pass.q's first B columns (returned). No allocation.
  nn::MatRef<T> forward(const nn::ConstMatRef<T>& x, Pass& pass) const;
  // Accumulates dL/dparams from dq (nA x B, the gradient with respect to the last forward's Q).
  void backward(Pass& pass, const nn::ConstMatRef<T>& dq);

 private:
  QNetworkSpec spec_;
  nn::Sequential<T> net_;
};

extern template class QNetwork<float>;
extern template class QNetwork<double>;

}  // namespace rlrepro::algos
