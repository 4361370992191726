#include "nn/init.hpp"

#include <cmath>

#include <Eigen/QR>

#include "core/error.hpp"

namespace rlrepro::nn {
namespace {

// Calls fn(weight map, bias map, fan_in) for each parametric layer.
template <typename T, typename Fn>
void for_each_parametric(Sequential<T>& net, Fn&& fn) {
  for (size_t i = 0; i < net.layer_count(); ++i) {
    if (auto* l = std::get_if<Linear<T>>(&net.layer(i))) fn(l->weight, l->bias, l->fan_in());
    else if (auto* c = std::get_if<Conv2d<T>>(&net.layer(i))) fn(c->weight, c->bias, c->fan_in());
  }
}

}  // namespace

template <typename T>
void init_pytorch_default(Sequential<T>& net, Rng& rng) {
  for_each_parametric(net, [&](MatMap<T>& w, VecMap<T>& b, long fan_in) {
    const double bound = 1.0 / std::sqrt(double(fan_in));
    for (Eigen::Index r = 0; r < w.rows(); ++r)
      for (Eigen::Index c = 0; c < w.cols(); ++c) w(r, c) = T(rng.uniform(-bound, bound));
    for (Eigen::Index r = 0; r < b.size(); ++r) b(r) = T(rng.uniform(-bound, bound));
  });
}

template <typename T>
void orthogonal_fill(MatRef<T> weight, double gain, Rng& rng) {
  const Eigen::Index rows = weight.rows(), cols = weight.cols();
  // As torch: draw rows x cols normals, factor the tall orientation, transpose back if needed.
  Eigen::MatrixXd a(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) a(r, c) = rng.normal();
  const bool wide = rows < cols;
  if (wide) a.transposeInPlace();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  const Eigen::MatrixXd r = qr.matrixQR().topRows(a.cols()).template triangularView<Eigen::Upper>();
  for (Eigen::Index k = 0; k < a.cols(); ++k)
    if (r(k, k) < 0) q.col(k) *= -1.0;
  if (wide) q.transposeInPlace();
  weight = (gain * q).cast<T>();
}

template <typename T>
void init_orthogonal(Sequential<T>& net, Rng& rng, const std::vector<double>& gains) {
  size_t count = 0;
  for_each_parametric(net, [&](MatMap<T>&, VecMap<T>&, long) { ++count; });
  if (gains.size() != 1 && gains.size() != count)
    fail("init_orthogonal: ", gains.size(), " gains for ", count, " parametric layers (give one, or one per layer)");
  size_t k = 0;
  for_each_parametric(net, [&](MatMap<T>& w, VecMap<T>& b, long) {
    orthogonal_fill<T>(w, gains.size() == 1 ? gains[0] : gains[k], rng);
    b.setZero();
    ++k;
  });
}

template void init_pytorch_default<float>(Sequential<float>&, Rng&);
template void init_pytorch_default<double>(Sequential<double>&, Rng&);
template void init_orthogonal<float>(Sequential<float>&, Rng&, const std::vector<double>&);
template void init_orthogonal<double>(Sequential<double>&, Rng&, const std::vector<double>&);
template void orthogonal_fill<float>(MatRef<float>, double, Rng&);
template void orthogonal_fill<double>(MatRef<double>, double, Rng&);

}  // namespace rlrepro::nn
