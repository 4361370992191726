#pragma once
// Regression losses with their gradients, PyTorch semantics with reduction='mean': the loss is the
// mean over all n x B elements, optionally weighted per sample (column) by w_b, i.e.
//   L = (1 / (n*B)) * sum_{i,b} w_b * l(pred(i,b) - target(i,b)),
// which is (w * loss_elementwise).mean() as prioritized replay implementations compute it.
//   MSE:        l(d) = d^2
//   Huber:      l(d) = d^2/2 if |d| <= delta, else delta * (|d| - delta/2)   (torch huber_loss)
//   Smooth L1:  l(d) = d^2/(2 beta) if |d| < beta, else |d| - beta/2        (torch smooth_l1_loss)
// Huber(delta) = delta * SmoothL1(beta = delta); they coincide at 1, the default of both.
// Each returns L and writes dL/dpred into grad (same shape as pred; may not alias pred/target).
#include "nn/types.hpp"

namespace rlrepro::nn {

template <typename T> T mse_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, MatRef<T> grad);
template <typename T>
T mse_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, const ConstWeightsRef<T>& weights, MatRef<T> grad);

template <typename T>
T huber_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, MatRef<T> grad, T delta = T(1));
template <typename T>
T huber_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, const ConstWeightsRef<T>& weights, MatRef<T> grad,
             T delta = T(1));

template <typename T>
T smooth_l1_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, MatRef<T> grad, T beta = T(1));
template <typename T>
T smooth_l1_loss(const ConstMatRef<T>& pred, const ConstMatRef<T>& target, const ConstWeightsRef<T>& weights,
                 MatRef<T> grad, T beta = T(1));

}  // namespace rlrepro::nn
