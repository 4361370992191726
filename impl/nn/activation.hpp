#pragma once
// Element-wise activations. Forward works in place on the layer below's output, and backward needs
// only that output y (ReLU: y > 0; Tanh: 1 - y^2), so no pre-activation copy is kept.
#include <string>

#include "nn/types.hpp"

namespace rlrepro::nn {

enum class Activation { Identity, ReLU, Tanh };

const char* activation_name(Activation a);
Activation parse_activation(const std::string& name);  // "identity" | "relu" | "tanh"; Error otherwise

// ReLU of one value with the semantics of std::max(v, 0) (and so of Eigen's cwiseMax(0), scalar
// and vectorised): NaN and -0 pass through unchanged. The hand-written loops that use it therefore
// give exactly the bits of the Eigen expressions they replaced.
template <typename T> inline T relu(T v) { return v < T(0) ? T(0) : v; }

// y = f(y), in place.
template <typename T> void activation_forward(Activation a, MatRef<T> y);
// dx = dy * f'(x) expressed through y = f(x); dx may alias dy.
template <typename T> void activation_backward(Activation a, const ConstMatRef<T>& y, const ConstMatRef<T>& dy, MatRef<T> dx);

}  // namespace rlrepro::nn
