#pragma once
// Fully connected layer y = W x + b over a batch (x: in x B, y: out x B). W and b are Eigen::Map
// views into the owning network's flat parameter vector (W column-major out x in, then b), and
// dW, db into its flat gradient vector at the same offsets; bind() re-points them after the
// network's storage moves (e.g. when a target network is copied).
#include <Eigen/Core>

#include "nn/types.hpp"

namespace rlrepro::nn {

template <typename T>
class Linear {
 public:
  Linear(int in_features, int out_features);
  Linear(const Linear& other);             // copies shape; maps point to the same storage until bind()
  Linear& operator=(const Linear& other);

  int in_features() const { return in_; }
  int out_features() const { return out_; }
  Eigen::Index param_count() const { return Eigen::Index(in_) * out_ + out_; }
  long fan_in() const { return in_; }

  // params/grads point at this layer's first parameter inside the network's flat vectors.
  void bind(T* params, T* grads);

  // y = W x + b. No allocation.
  void forward(const ConstMatRef<T>& x, MatRef<T> y) const;
  // y = relu(W x + b): forward() and a following in-place ReLU in one pass over y (for float, in
  // the GEMM's epilogue), with the same operations in the same order (so the same bits).
  void forward_relu(const ConstMatRef<T>& x, MatRef<T> y) const;
  // dW += dy x^T, db += sum over the batch of dy; and dx = W^T dy when dx != nullptr. No allocation.
  void backward(const ConstMatRef<T>& x, const ConstMatRef<T>& dy, MatRef<T>* dx);
  // The same where x is the output of a ReLU, with dx the gradient below that ReLU:
  // dx = (W^T dy) where x > 0, else 0 - backward() then the ReLU's backward, the ReLU's select
  // fused into the product (for float, in the GEMM's epilogue). The same bits.
  void backward_through_relu(const ConstMatRef<T>& x, const ConstMatRef<T>& dy, MatRef<T> dx);

  MatMap<T> weight{nullptr, 0, 0}, weight_grad{nullptr, 0, 0};
  VecMap<T> bias{nullptr, 0}, bias_grad{nullptr, 0};

 private:
  void accumulate_parameter_gradients(const ConstMatRef<T>& x, const ConstMatRef<T>& dy);  // dW, db
  int in_, out_;
};

extern template class Linear<float>;
extern template class Linear<double>;

}  // namespace rlrepro::nn
