#pragma once
// Parameter initialisers, drawing only from an rlrepro::Rng.
//  - PyTorch's default for Linear and Conv2d: weights and biases ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in))
//    (kaiming_uniform with a = sqrt(5) gives exactly that bound for the weights).
//  - Orthogonal with gain (PPO): W = gain * Q with Q from the QR decomposition of a standard normal
//    matrix, signs fixed by diag(R) so Q is Haar-distributed (as torch.nn.init.orthogonal_); rows
//    orthonormal when out <= in (W W^T = gain^2 I), columns otherwise; biases zero.
// Values are drawn in PyTorch's row-major order of the weight ([out, in] / [OC, C, k, k]).
#include <vector>

#include "core/rng.hpp"
#include "nn/sequential.hpp"

namespace rlrepro::nn {

template <typename T> void init_pytorch_default(Sequential<T>& net, Rng& rng);

// gains: one per parametric layer in order (e.g. {sqrt(2), sqrt(2), 0.01} for a PPO policy);
// a single value applies to every layer.
template <typename T> void init_orthogonal(Sequential<T>& net, Rng& rng, const std::vector<double>& gains);

// One weight matrix (rows x cols), orthogonal as above.
template <typename T> void orthogonal_fill(MatRef<T> weight, double gain, Rng& rng);

}  // namespace rlrepro::nn
