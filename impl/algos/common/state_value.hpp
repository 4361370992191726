#pragma once
// A state-value function V(s) with its Polyak target Vbar and its Adam optimiser: the value network
// of SAC v1 (Haarnoja et al. 2018a), SPAC and EAC, which all fit V to a target built from the
// critics and the policy, and bootstrap the critics from Vbar(s'). Each algorithm computes its own
// regression target; the loss, gradients, target update and checkpoint keys ("v.", "v_target.",
// "v_opt") are the same for all three. No allocation after construction.
#include <string>
#include <vector>

#include "algos/common/gemm_cost.hpp"
#include "core/archive.hpp"
#include "core/rng.hpp"
#include "nn/sequential.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {

template <typename T>
class StateValue {
 public:
  StateValue() = default;  // no value network (SAC v2)
  // ReLU MLP obs_dim -> hidden -> 1, PyTorch's default init from init_rng; Vbar starts as a copy.
  StateValue(int obs_dim, const std::vector<int>& hidden, double lr, int max_batch, Rng& init_rng);

  // Zeroes V's gradient, then mean_b 1/2 (V(s_b) - target(b))^2 and its gradient. V(s_b) is kept in
  // values() (the network before this update's step). target is the algorithm's regression target
  // of sample b, evaluated inside the loss loop: a separate loop filling a row would be vectorised by
  // GCC, and a vectorised branch (SPAC's regulariser) loses its fused multiply-add, which changes
  // the rounding of every curve.
  template <class Target>
  T loss_and_grad(const nn::ConstMatRef<T>& obs, const Target& target) {
    const Eigen::Index B = obs.cols();
    v_.zero_grad();
    const auto v = v_.forward(obs, ws_);
    T loss = T(0);
    for (Eigen::Index i = 0; i < B; ++i) {
      values_(i) = v(0, i);
      const T delta = v(0, i) - T(target(i));
      loss += T(0.5) * delta * delta;
      grad_(i) = delta / T(B);
    }
    v_.backward(ws_, grad_.head(B));
    return loss / T(B);
  }
  const nn::RowVec<T>& values() const { return values_; }
  // Vbar(next_obs) as a 1 x B block of the target's workspace.
  Eigen::Block<nn::Mat<T>> bootstrap(const nn::ConstMatRef<T>& next_obs);

  void step();
  void soft_update_target(double tau);
  void check_parameters() const;  // "value network parameters"

  nn::Sequential<T>& net() { return v_; }
  nn::Sequential<T>& target() { return v_target_; }
  const nn::Sequential<T>& net() const { return v_; }

  // The GEMMs of one fit (forward and backward of V) and of one bootstrap (forward of Vbar).
  void add_cost(int B, UpdateCost& c) const;

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  nn::Sequential<T> v_, v_target_;
  optim::Adam<T> opt_{0};
  typename nn::Sequential<T>::Workspace ws_, target_ws_;
  nn::RowVec<T> values_, grad_;
};

extern template class StateValue<float>;
extern template class StateValue<double>;

}  // namespace rlrepro::algos
