#pragma once
// The actor of DDPG and TD3: an MLP obs -> ReLU hidden layers -> Linear |A| -> tanh, acting in the
// unit box [-1, 1]^|A| (max_action * tanh in sfujim/TD3, with the scale moved into ActionScaling).
// Initialisation: PyTorch's default everywhere (U(-1/sqrt(fan_in), 1/sqrt(fan_in)), which is also
// Lillicrap et al.'s rule for the hidden layers), and optionally the final Linear layer drawn again
// from U(-b, b) (Lillicrap et al. 2016, Sec. 7: b = 3e-3, "to ensure the initial outputs for the
// policy and value estimates were near zero").
#include <vector>

#include "core/archive.hpp"
#include "core/rng.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::algos {

// Redraws the weights and biases of net's last Linear layer from U(-bound, bound) in PyTorch's
// row-major order (weights, then biases).
template <typename T>
void init_last_linear_uniform(nn::Sequential<T>& net, double bound, Rng& rng);

template <typename T>
class DeterministicActor {
 public:
  using Workspace = typename nn::Sequential<T>::Workspace;

  DeterministicActor() = default;
  // final_layer_bound > 0: the last layer from U(-b, b) after the default init; 0: default only.
  DeterministicActor(int obs_dim, int action_dim, const std::vector<int>& hidden, double final_layer_bound,
                     Rng& init_rng);

  int obs_dim() const { return net_.input_dim(); }
  int action_dim() const { return net_.output_dim(); }
  nn::Sequential<T>& net() { return net_; }
  const nn::Sequential<T>& net() const { return net_; }

  Workspace make_workspace(int max_batch) const { return net_.make_workspace(max_batch); }
  // pi(s) in [-1, 1]: action_dim x B block inside ws.
  Eigen::Block<nn::Mat<T>> forward(const nn::ConstMatRef<T>& obs, Workspace& ws) const { return net_.forward(obs, ws); }
  // Accumulates dL/dtheta from dL/d(action) of ws's last forward.
  void backward(Workspace& ws, const nn::ConstMatRef<T>& daction) { net_.backward(ws, daction); }

  void save(ArchiveWriter& w, const std::string& prefix) const { net_.save(w, prefix); }
  void load(const ArchiveReader& r, const std::string& prefix) { net_.load(r, prefix); }

 private:
  nn::Sequential<T> net_;
};

extern template class DeterministicActor<float>;
extern template class DeterministicActor<double>;

}  // namespace rlrepro::algos
