#include "nn/linear.hpp"

#include "core/error.hpp"
#include "nn/matmul.hpp"

namespace rlrepro::nn {

template <typename T>
Linear<T>::Linear(int in_features, int out_features) : in_(in_features), out_(out_features) {
  if (in_features <= 0 || out_features <= 0)
    fail("Linear: in_features and out_features must be positive, got ", in_features, " and ", out_features);
}

template <typename T>
Linear<T>::Linear(const Linear& o)
    : weight(o.weight), weight_grad(o.weight_grad), bias(o.bias), bias_grad(o.bias_grad), in_(o.in_), out_(o.out_) {}

template <typename T>
Linear<T>& Linear<T>::operator=(const Linear& o) {
  if (this == &o) return *this;
  in_ = o.in_;
  out_ = o.out_;
  bind(const_cast<T*>(o.weight.data()), const_cast<T*>(o.weight_grad.data()));
  return *this;
}

template <typename T>
void Linear<T>::bind(T* params, T* grads) {
  // Placement new is how Eigen documents re-pointing a Map.
  new (&weight) MatMap<T>(params, out_, in_);
  new (&bias) VecMap<T>(params + Eigen::Index(out_) * in_, out_);
  new (&weight_grad) MatMap<T>(grads, out_, in_);
  new (&bias_grad) VecMap<T>(grads + Eigen::Index(out_) * in_, out_);
}

template <typename T>
void Linear<T>::forward(const ConstMatRef<T>& x, MatRef<T> y) const {
  affine<T>(weight, bias.data(), x, y, false);
}

template <typename T>
void Linear<T>::forward_relu(const ConstMatRef<T>& x, MatRef<T> y) const {
  affine<T>(weight, bias.data(), x, y, true);
}

template <typename T>
void Linear<T>::accumulate_parameter_gradients(const ConstMatRef<T>& x, const ConstMatRef<T>& dy) {
  matmul<T>(Trans::no, dy, Trans::yes, x, weight_grad, true);
  bias_grad += dy.rowwise().sum();
}

template <typename T>
void Linear<T>::backward(const ConstMatRef<T>& x, const ConstMatRef<T>& dy, MatRef<T>* dx) {
  accumulate_parameter_gradients(x, dy);
  if (dx) matmul<T>(Trans::yes, weight, Trans::no, dy, *dx, false);
}

template <typename T>
void Linear<T>::backward_through_relu(const ConstMatRef<T>& x, const ConstMatRef<T>& dy, MatRef<T> dx) {
  accumulate_parameter_gradients(x, dy);
  // x is the ReLU's output: the layer's input.
  matmul_relu_backward<T>(Trans::yes, weight, Trans::no, dy, x, dx);
}

template class Linear<float>;
template class Linear<double>;

}  // namespace rlrepro::nn
