#pragma once
// The matrix products of an update, listed so a benchmark can report FLOPs and time the same
// shapes through the layers' GEMM alone. A product of (m x k) by (k x n) costs 2 m n k FLOPs; element-wise
// work (activations, losses, Adam) is not counted: it is O(params + batch), far below the GEMMs.
//
// Per Linear layer (out x in) on a batch B (Sequential's kernels, see nn/linear.cpp):
//   forward                y = W x          out x B by in: 2 out in B
//   backward, parameters   dW += dy x^T     out x in by B: 2 out in B
//   backward, input        dx = W^T dy      in x B by out: 2 out in B  (skipped for layer 0 unless
//                                            the input gradient is wanted)
// Per Conv2d layer, as im2col GEMMs over its P = OH x OW output positions (nn/conv2d.cpp), with the
// patch size K = in_channels x kernel^2 and O = out_channels:
//   forward                O x (P B) by K;  parameters: O x K by (P B);  input: K x (P B) by O
#include <string>
#include <vector>

#include "nn/sequential.hpp"

namespace rlrepro::algos {

struct GemmShape {
  int m = 0, n = 0, k = 0;   // (m x k) * (k x n)
  bool lhs_transposed = false, rhs_transposed = false;
  double flops() const { return 2.0 * m * n * k; }
  bool operator==(const GemmShape&) const = default;
};

struct UpdateCost {
  std::vector<GemmShape> gemms;
  double flops() const {
    double f = 0;
    for (const auto& g : gemms) f += g.flops();
    return f;
  }
};

// Appends the GEMMs of one forward pass of net on `batch` columns.
template <typename T>
void add_forward(const nn::Sequential<T>& net, int batch, UpdateCost& cost) {
  for (size_t i = 0; i < net.layer_count(); ++i) {
    if (const auto* l = std::get_if<nn::Linear<T>>(&net.layer(i))) {
      cost.gemms.push_back({l->out_features(), batch, l->in_features(), false, false});
    } else if (const auto* c = std::get_if<nn::Conv2d<T>>(&net.layer(i))) {
      const nn::Conv2dSpec& s = c->spec();
      cost.gemms.push_back({s.out_channels, s.out_height() * s.out_width() * batch, s.patch_size(), false, false});
    }
  }
}

// Appends one backward pass: parameter gradients when `params`, input gradients when `input`
// (input_rows: how many rows of the input gradient are wanted at layer 0; 0 = none).
template <typename T>
void add_backward(const nn::Sequential<T>& net, int batch, bool params, int input_rows, UpdateCost& cost) {
  bool first = true;
  for (size_t i = 0; i < net.layer_count(); ++i) {
    if (const auto* l = std::get_if<nn::Linear<T>>(&net.layer(i))) {
      if (params) cost.gemms.push_back({l->out_features(), l->in_features(), batch, false, true});
      const int rows = first ? input_rows : l->in_features();
      if (rows > 0) cost.gemms.push_back({rows, batch, l->out_features(), true, false});
    } else if (const auto* c = std::get_if<nn::Conv2d<T>>(&net.layer(i))) {
      const nn::Conv2dSpec& s = c->spec();
      const int columns = s.out_height() * s.out_width() * batch;
      if (params) cost.gemms.push_back({s.out_channels, s.patch_size(), columns, false, true});
      if (!first || input_rows > 0) cost.gemms.push_back({s.patch_size(), columns, s.out_channels, true, false});
    } else {
      continue;
    }
    first = false;
  }
}

// Anything whose update cost a benchmark can report (SAC, TD3, DDPG agents implement it).
class HasUpdateCost {
 public:
  virtual ~HasUpdateCost() = default;
  virtual UpdateCost update_cost() const = 0;
};

}  // namespace rlrepro::algos
