#pragma once
// dL/d(input) of a network's last forward pass WITHOUT touching its parameter gradients: what an
// actor needs from a critic (dQ/d(action)) when the critic itself is not being trained by that
// loss. Sequential::backward would also accumulate dL/dW (a GEMM per layer, wasted here and wrong
// to leave in the critic's gradient buffer). Linear and activation layers only.
#include "nn/sequential.hpp"

namespace rlrepro::algos {

// dy: output_dim x ws.batch. dx: (input_dim - skip_rows) x ws.batch, the gradient with respect to
// input rows skip_rows.. only (a critic's action rows below its observation rows: the first layer's
// GEMM then skips the observation columns of W). Uses ws.grad_a / ws.grad_b as scratch.
// No allocation.
template <typename T>
void input_gradient(const nn::Sequential<T>& net, typename nn::Sequential<T>::Workspace& ws,
                    const nn::ConstMatRef<T>& dy, nn::MatRef<T> dx, int skip_rows = 0);

extern template void input_gradient<float>(const nn::Sequential<float>&, nn::Sequential<float>::Workspace&,
                                           const nn::ConstMatRef<float>&, nn::MatRef<float>, int);
extern template void input_gradient<double>(const nn::Sequential<double>&, nn::Sequential<double>::Workspace&,
                                            const nn::ConstMatRef<double>&, nn::MatRef<double>, int);

}  // namespace rlrepro::algos
