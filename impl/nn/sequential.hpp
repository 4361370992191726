#pragma once
// A feed-forward network: a chain of Linear, Conv2d and activation layers whose parameters live
// in ONE flat vector (and gradients in a parallel one), so optimisers, target-network updates,
// gradient clipping and save/load work on plain vectors. Layers hold Eigen::Map views into that
// storage; copying or moving a network re-points the copy's maps at the copy's own vectors.
//
// Forward and backward run over a batch (features x B) with a caller-owned Workspace sized for a
// maximum batch; once the workspace exists neither allocates. forward() is const, so a target
// network can be evaluated through a const reference.
#include <string>
#include <variant>
#include <vector>

#include "nn/activation.hpp"
#include "nn/conv2d.hpp"
#include "nn/linear.hpp"
#include "nn/types.hpp"

namespace rlrepro {
class ArchiveWriter;
class ArchiveReader;
}  // namespace rlrepro

namespace rlrepro::nn {

template <typename T>
class Sequential {
 public:
  using Layer = std::variant<Linear<T>, Conv2d<T>, Activation>;

  // Activations of one forward pass and the gradient buffers of the backward pass.
  struct Workspace {
    int max_batch = 0;
    int batch = 0;                        // batch of the last forward()
    Mat<T> input;                         // copy of the last input (Linear's backward needs it)
    std::vector<Mat<T>> outputs;          // one per parametric layer; activations work in place
    std::vector<int> output_of;           // layer -> index into outputs (-1: the input)
    std::vector<Conv2dScratch<T>> conv;   // one per layer (empty for non-conv layers)
    Mat<T> grad_a, grad_b;                // ping-pong buffers for dL/d(activations)
  };

  Sequential() = default;
  explicit Sequential(int input_dim);
  Sequential(const Sequential& other);
  Sequential(Sequential&& other) noexcept;
  Sequential& operator=(const Sequential& other);
  Sequential& operator=(Sequential&& other) noexcept;

  // Builders (append one layer; parameters of the new layer start at zero; see init.hpp).
  Sequential& linear(int out_features);
  Sequential& conv2d(const Conv2dSpec& spec);  // spec.input_size() must equal output_dim()
  Sequential& activation(Activation a);

  int input_dim() const { return input_dim_; }
  int output_dim() const { return output_dim_; }
  size_t layer_count() const { return layers_.size(); }
  const Layer& layer(size_t i) const { return layers_[i]; }
  Layer& layer(size_t i) { return layers_[i]; }
  Eigen::Index param_count() const { return params_.size(); }
  std::string describe() const;  // e.g. "17 -> linear 256 -> relu -> linear 6"

  Vec<T>& params() { return params_; }
  const Vec<T>& params() const { return params_; }
  Vec<T>& grads() { return grads_; }
  const Vec<T>& grads() const { return grads_; }
  void zero_grad() { grads_.setZero(); }

  // Structural equality (same layers and shapes), used to check copies and loads.
  bool same_architecture(const Sequential& other) const;

  Workspace make_workspace(int max_batch) const;
  // Output block (output_dim x B) inside ws. x: input_dim x B with B <= ws.max_batch.
  Eigen::Block<Mat<T>> forward(const ConstMatRef<T>& x, Workspace& ws) const;
  // Backpropagates dy (output_dim x ws.batch) through the last forward(); accumulates into grads().
  void backward(Workspace& ws, const ConstMatRef<T>& dy);
  // Same, and writes dL/dx (input_dim x ws.batch) into dx.
  void backward(Workspace& ws, const ConstMatRef<T>& dy, MatRef<T> dx);

  // Each parametric layer i stores "<prefix>layer<i>.weight" (PyTorch's shape: [out,in] or
  // [OC,C,k,k], row-major) and "<prefix>layer<i>.bias" ([out]); plus "<prefix>architecture".
  void save(ArchiveWriter& out, const std::string& prefix) const;
  // Errors name the layer and both shapes on mismatch; nothing is modified unless all entries fit.
  void load(const ArchiveReader& in, const std::string& prefix);

 private:
  void append(Layer layer, Eigen::Index params, int out_dim);
  void rebind();
  void backward_impl(Workspace& ws, const ConstMatRef<T>& dy, MatRef<T>* dx);

  int input_dim_ = 0, output_dim_ = 0;
  std::vector<Layer> layers_;
  std::vector<Eigen::Index> offsets_;  // first parameter of each layer in params_
  std::vector<int> dims_;              // output dimension of each layer
  Vec<T> params_, grads_;
};

// An MLP: Linear layers of the given hidden sizes, each followed by hidden_act, then a Linear to
// output_dim followed by output_act (Identity adds no layer).
template <typename T>
Sequential<T> make_mlp(int input_dim, const std::vector<int>& hidden, int output_dim,
                       Activation hidden_act = Activation::ReLU, Activation output_act = Activation::Identity);

// A conv trunk and an MLP head, e.g. the MinAtar DQN of Young & Tian (2019):
// make_conv_net<float>({.in_channels = C, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3}, {128}, nA)
// = conv 3x3x16 stride 1 -> ReLU -> Linear 128 -> ReLU -> Linear nA.
template <typename T>
Sequential<T> make_conv_net(const Conv2dSpec& conv, const std::vector<int>& hidden, int output_dim,
                            Activation act = Activation::ReLU);

extern template class Sequential<float>;
extern template class Sequential<double>;

}  // namespace rlrepro::nn
