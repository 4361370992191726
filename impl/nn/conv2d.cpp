#include "nn/conv2d.hpp"

#include <cstring>

#include "core/error.hpp"
#include "nn/matmul.hpp"

namespace rlrepro::nn {

void Conv2dSpec::validate() const {
  if (in_channels <= 0) fail("Conv2d: in_channels must be positive, got ", in_channels);
  if (out_channels <= 0) fail("Conv2d: out_channels must be positive, got ", out_channels);
  if (in_height <= 0 || in_width <= 0) fail("Conv2d: input height/width must be positive, got ", in_height, "x", in_width);
  if (kernel <= 0) fail("Conv2d: kernel must be positive, got ", kernel);
  if (stride <= 0) fail("Conv2d: stride must be positive, got ", stride);
  if (padding < 0) fail("Conv2d: padding must be >= 0, got ", padding);
  if (in_height + 2 * padding < kernel || in_width + 2 * padding < kernel)
    fail("Conv2d: kernel ", kernel, " larger than the padded input ", in_height + 2 * padding, "x", in_width + 2 * padding);
}

namespace {

// One receptive field wholly inside the image, as C*K rows of K contiguous values; K known at
// compile time (KC > 0) so each row is a few moves instead of a counted loop (the loop was a quarter
// of a MinAtar DQN run's time in `perf record`); KC = 0 takes K at run time.
template <int KC, typename T>
void copy_inner_field(T* col, const T* img, int C, int H, int W, int K, int y0, int x0) {
  const int k = KC > 0 ? KC : K;
  for (int c = 0; c < C; ++c)
    for (int ky = 0; ky < k; ++ky) {
      const T* row = img + (c * H + y0 + ky) * W + x0;
      for (int kx = 0; kx < k; ++kx) *col++ = row[kx];
    }
}

// K = 3 (MinAtar's network): every row but the field's last is moved as 4 values, one vector load
// and store; the 4th value lands on the next row's first slot, which the next move overwrites, and
// its source is the first value of the image row below, which exists for every row but the field's
// last (copied exactly). About a third of the moves of the 3-value copies.
template <typename T>
void copy_inner_field_3(T* col, const T* img, int C, int H, int W, int y0, int x0) {
  for (int c = 0; c < C; ++c, col += 9) {
    const T* row = img + (c * H + y0) * W + x0;
    std::memcpy(col, row, 4 * sizeof(T));
    std::memcpy(col + 3, row + W, 4 * sizeof(T));
    if (c + 1 < C) {
      std::memcpy(col + 6, row + 2 * W, 4 * sizeof(T));
    } else {
      col[6] = row[2 * W], col[7] = row[2 * W + 1], col[8] = row[2 * W + 2];
    }
  }
}

template <typename T>
void copy_inner_field_any(T* col, const T* img, int C, int H, int W, int K, int y0, int x0) {
  switch (K) {
    case 1: return copy_inner_field<1>(col, img, C, H, W, K, y0, x0);
    case 2: return copy_inner_field<2>(col, img, C, H, W, K, y0, x0);
    case 3: return copy_inner_field_3(col, img, C, H, W, y0, x0);
    case 4: return copy_inner_field<4>(col, img, C, H, W, K, y0, x0);
    case 5: return copy_inner_field<5>(col, img, C, H, W, K, y0, x0);
    default: return copy_inner_field<0>(col, img, C, H, W, K, y0, x0);
  }
}

}  // namespace

template <typename T>
void im2col(const Conv2dSpec& spec, const ConstMatRef<T>& x, Mat<T>& columns) {
  const int C = spec.in_channels, H = spec.in_height, W = spec.in_width, K = spec.kernel;
  const int S = spec.stride, P = spec.padding, OH = spec.out_height(), OW = spec.out_width();
  const Eigen::Index batch = x.cols(), positions = Eigen::Index(OH) * OW;
  if (x.rows() != spec.input_size() || columns.rows() != spec.patch_size() || columns.cols() < positions * batch)
    fail("im2col: input ", x.rows(), "x", batch, " / columns ", columns.rows(), "x", columns.cols(), " do not fit the spec");
  // A field wholly inside the image (every position when there is no padding) is copied without
  // the bounds test per value of the general loop.
  for (Eigen::Index b = 0; b < batch; ++b) {
    const T* img = x.col(b).data();
    for (int oy = 0; oy < OH; ++oy)
      for (int ox = 0; ox < OW; ++ox) {
        T* col = columns.col(b * positions + oy * OW + ox).data();
        const int y0 = oy * S - P, x0 = ox * S - P;
        if (y0 >= 0 && y0 + K <= H && x0 >= 0 && x0 + K <= W) {
          copy_inner_field_any(col, img, C, H, W, K, y0, x0);
          continue;
        }
        for (int c = 0; c < C; ++c)
          for (int ky = 0; ky < K; ++ky) {
            const int iy = y0 + ky;
            for (int kx = 0; kx < K; ++kx) {
              const int ix = x0 + kx;
              *col++ = (iy >= 0 && iy < H && ix >= 0 && ix < W) ? img[(c * H + iy) * W + ix] : T(0);
            }
          }
      }
  }
}

template <typename T>
void Conv2dScratch<T>::resize(const Conv2dSpec& spec, int max_batch) {
  const Eigen::Index positions = Eigen::Index(spec.out_height()) * spec.out_width() * max_batch;
  columns.setZero(spec.patch_size(), positions);
  result.setZero(spec.out_channels, positions);
  column_grads.setZero(spec.patch_size(), positions);
}

template <typename T>
Conv2d<T>::Conv2d(const Conv2dSpec& spec) : spec_(spec) {
  spec_.validate();
}

template <typename T>
Conv2d<T>::Conv2d(const Conv2d& o)
    : weight(o.weight), weight_grad(o.weight_grad), bias(o.bias), bias_grad(o.bias_grad), spec_(o.spec_) {}

template <typename T>
Conv2d<T>& Conv2d<T>::operator=(const Conv2d& o) {
  if (this == &o) return *this;
  spec_ = o.spec_;
  bind(const_cast<T*>(o.weight.data()), const_cast<T*>(o.weight_grad.data()));
  return *this;
}

template <typename T>
void Conv2d<T>::bind(T* params, T* grads) {
  const Eigen::Index oc = spec_.out_channels, patch = spec_.patch_size();
  new (&weight) MatMap<T>(params, oc, patch);
  new (&bias) VecMap<T>(params + oc * patch, oc);
  new (&weight_grad) MatMap<T>(grads, oc, patch);
  new (&bias_grad) VecMap<T>(grads + oc * patch, oc);
}

template <typename T>
void Conv2d<T>::forward(const ConstMatRef<T>& x, MatRef<T> y, Conv2dScratch<T>& s) const {
  const Eigen::Index batch = x.cols(), positions = Eigen::Index(spec_.out_height()) * spec_.out_width();
  if (x.rows() != spec_.input_size() || y.rows() != spec_.output_size() || y.cols() != batch)
    fail("Conv2d::forward: input ", x.rows(), "x", batch, " / output ", y.rows(), "x", y.cols(), ", expected ",
         spec_.input_size(), " / ", spec_.output_size(), " rows");
  if (s.columns.cols() < positions * batch) fail("Conv2d::forward: scratch sized for fewer than ", batch, " samples");

  im2col(spec_, x, s.columns);
  // The bias is added in the product's epilogue: one rounding of the same sum as adding it after
  // the transpose below, so the same bits.
  auto result = s.result.leftCols(positions * batch);
  affine<T>(weight, bias.data(), s.columns.leftCols(positions * batch), result, false);
  // result is channel x (sample, position); each output column wants (channel, position).
  for (Eigen::Index b = 0; b < batch; ++b)
    MatMap<T>(y.col(b).data(), positions, spec_.out_channels) = result.middleCols(b * positions, positions).transpose();
}

template <typename T>
void Conv2d<T>::backward(const ConstMatRef<T>& dy, MatRef<T>* dx, Conv2dScratch<T>& s) {
  const int C = spec_.in_channels, H = spec_.in_height, W = spec_.in_width, K = spec_.kernel;
  const int S = spec_.stride, P = spec_.padding, OH = spec_.out_height(), OW = spec_.out_width();
  const Eigen::Index batch = dy.cols(), positions = Eigen::Index(OH) * OW;
  if (dy.rows() != spec_.output_size()) fail("Conv2d::backward: dy has ", dy.rows(), " rows, expected ", spec_.output_size());
  auto dresult = s.result.leftCols(positions * batch);
  for (Eigen::Index b = 0; b < batch; ++b)
    dresult.middleCols(b * positions, positions) =
        Eigen::Map<const Mat<T>>(dy.col(b).data(), positions, spec_.out_channels).transpose();
  const auto columns = s.columns.leftCols(positions * batch);
  matmul<T>(Trans::no, dresult, Trans::yes, columns, weight_grad, true);
  bias_grad += dresult.rowwise().sum();
  if (!dx) return;

  auto column_grads = s.column_grads.leftCols(positions * batch);
  matmul<T>(Trans::yes, weight, Trans::no, dresult, column_grads, false);
  dx->setZero();
  // col2im: the transpose of im2col, so overlapping receptive fields add up.
  for (Eigen::Index b = 0; b < batch; ++b) {
    T* img = dx->col(b).data();
    for (int oy = 0; oy < OH; ++oy)
      for (int ox = 0; ox < OW; ++ox) {
        const T* col = column_grads.col(b * positions + oy * OW + ox).data();
        for (int c = 0; c < C; ++c)
          for (int ky = 0; ky < K; ++ky) {
            const int iy = oy * S - P + ky;
            for (int kx = 0; kx < K; ++kx, ++col) {
              const int ix = ox * S - P + kx;
              if (iy >= 0 && iy < H && ix >= 0 && ix < W) img[(c * H + iy) * W + ix] += *col;
            }
          }
      }
  }
}

template class Conv2d<float>;
template class Conv2d<double>;
template struct Conv2dScratch<float>;
template struct Conv2dScratch<double>;
template void im2col<float>(const Conv2dSpec&, const ConstMatRef<float>&, Mat<float>&);
template void im2col<double>(const Conv2dSpec&, const ConstMatRef<double>&, Mat<double>&);

}  // namespace rlrepro::nn
