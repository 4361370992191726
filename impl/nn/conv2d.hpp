#pragma once
// 2-D convolution (cross-correlation, as PyTorch's Conv2d) over a batch of small images.
// Input column: C*H*W values, channel-major (index c*H*W + y*W + x); output column likewise with
// out_channels x OH x OW, OH = (H + 2*padding - kernel) / stride + 1. Computed as im2col followed by
// one GEMM for the whole batch; the caller owns the im2col and result buffers (Conv2dScratch).
// Weight: out_channels x (C*kernel*kernel), column index c*k*k + ky*k + kx (PyTorch's
// [OC, C, k, k] order when read row by row), then the bias (out_channels).
#include <Eigen/Core>

#include "nn/types.hpp"

namespace rlrepro::nn {

struct Conv2dSpec {
  int in_channels = 1, in_height = 1, in_width = 1;
  int out_channels = 1, kernel = 3, stride = 1, padding = 0;
  int out_height() const { return (in_height + 2 * padding - kernel) / stride + 1; }
  int out_width() const { return (in_width + 2 * padding - kernel) / stride + 1; }
  int patch_size() const { return in_channels * kernel * kernel; }
  int input_size() const { return in_channels * in_height * in_width; }
  int output_size() const { return out_channels * out_height() * out_width(); }
  void validate() const;  // Error naming the offending field
};

// Buffers of one Conv2d layer for batches up to max_batch.
template <typename T>
struct Conv2dScratch {
  Mat<T> columns;         // patch_size x (OH*OW*max_batch): im2col of the input
  Mat<T> result;          // out_channels x (OH*OW*max_batch): W * columns, then dL/d(result)
  Mat<T> column_grads;    // patch_size x (OH*OW*max_batch): W^T * dL/d(result), for dL/dx
  void resize(const Conv2dSpec& spec, int max_batch);
};

// columns (patch_size x >= OH*OW*B): column b*OH*OW + oy*OW + ox is the receptive field of that
// output position of sample b, row c*k*k + ky*k + kx, zero where the field leaves the padded image.
template <typename T>
void im2col(const Conv2dSpec& spec, const ConstMatRef<T>& x, Mat<T>& columns);

template <typename T>
class Conv2d {
 public:
  explicit Conv2d(const Conv2dSpec& spec);
  Conv2d(const Conv2d& other);
  Conv2d& operator=(const Conv2d& other);

  const Conv2dSpec& spec() const { return spec_; }
  Eigen::Index param_count() const { return Eigen::Index(spec_.out_channels) * spec_.patch_size() + spec_.out_channels; }
  long fan_in() const { return spec_.patch_size(); }
  void bind(T* params, T* grads);

  // y (output_size x B) from x (input_size x B). Leaves im2col of x in scratch for backward.
  void forward(const ConstMatRef<T>& x, MatRef<T> y, Conv2dScratch<T>& scratch) const;
  // Accumulates dW, db; writes dx (input_size x B) when dx != nullptr. Uses the scratch of the
  // forward call of the same batch.
  void backward(const ConstMatRef<T>& dy, MatRef<T>* dx, Conv2dScratch<T>& scratch);

  MatMap<T> weight{nullptr, 0, 0}, weight_grad{nullptr, 0, 0};
  VecMap<T> bias{nullptr, 0}, bias_grad{nullptr, 0};

 private:
  Conv2dSpec spec_;
};

extern template class Conv2d<float>;
extern template class Conv2d<double>;
extern template struct Conv2dScratch<float>;
extern template struct Conv2dScratch<double>;

}  // namespace rlrepro::nn
