#include "nn/activation.hpp"

#include "core/error.hpp"

namespace rlrepro::nn {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::Identity: return "identity";
    case Activation::ReLU: return "relu";
    case Activation::Tanh: return "tanh";
  }
  return "?";
}

Activation parse_activation(const std::string& name) {
  if (name == "identity") return Activation::Identity;
  if (name == "relu") return Activation::ReLU;
  if (name == "tanh") return Activation::Tanh;
  fail("unknown activation '", name, "' (expected identity, relu or tanh)");
}

template <typename T> void activation_forward(Activation a, MatRef<T> y) {
  switch (a) {
    case Activation::Identity: return;
    case Activation::ReLU:
      // Column by column over raw pointers: Eigen's strided-block loop spends more on per-column
      // alignment bookkeeping than on the maxima of a 64-row column.
      for (Eigen::Index c = 0; c < y.cols(); ++c) {
        T* col = y.col(c).data();
        for (Eigen::Index r = 0; r < y.rows(); ++r) col[r] = relu(col[r]);
      }
      return;
    case Activation::Tanh: y = y.array().tanh(); return;
  }
}

template <typename T>
void activation_backward(Activation a, const ConstMatRef<T>& y, const ConstMatRef<T>& dy, MatRef<T> dx) {
  switch (a) {
    case Activation::Identity:
      if (dx.data() != dy.data()) dx = dy;
      return;
    // At x = 0 the subgradient 0 is used, as PyTorch does.
    case Activation::ReLU:
      for (Eigen::Index c = 0; c < dx.cols(); ++c) {
        const T* yc = y.col(c).data();
        const T* dyc = dy.col(c).data();
        T* dxc = dx.col(c).data();
        for (Eigen::Index r = 0; r < dx.rows(); ++r) dxc[r] = yc[r] > T(0) ? dyc[r] : T(0);
      }
      return;
    case Activation::Tanh: dx = dy.array() * (T(1) - y.array().square()); return;
  }
}

template void activation_forward<float>(Activation, MatRef<float>);
template void activation_forward<double>(Activation, MatRef<double>);
template void activation_backward<float>(Activation, const ConstMatRef<float>&, const ConstMatRef<float>&, MatRef<float>);
template void activation_backward<double>(Activation, const ConstMatRef<double>&, const ConstMatRef<double>&, MatRef<double>);

}  // namespace rlrepro::nn
