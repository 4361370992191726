#include "nn/loss.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::nn {
namespace {

template <typename T>
void check_shapes(const char* what, const ConstMatRef<T>& pred, const ConstMatRef<T>& target, const MatRef<T>& grad,
                  const ConstWeightsRef<T>* weights) {
  if (target.rows() != pred.rows() || target.cols() != pred.cols() || grad.rows() != pred.rows() ||
      grad.cols() != pred.cols())
    fail(what, ": pred ", pred.rows(), "x", pred.cols(), ", target ", target.rows(), "x", target.cols(), ", grad ",
         grad.rows(), "x", grad.cols(), " must all have the same shape");
  if (weights && weights->size() != pred.cols())
    fail(what, ": ", weights->size(), " weights for a batch of ", pred.cols());
  if (pred.size() == 0) fail(what, ": empty batch");
}

// elementwise(d) -> {loss, dloss/dd}; the rest (weights, mean) is shared by every loss.
template <typename T, typename Elementwise>
T reduce_mean(const char* what, const ConstMatRef<T>& pred, const ConstMatRef<T>& target, const ConstWeightsRef<T>* weights,
              MatRef<T> grad, Elementwise elementwise) {
  check_shapes(what, pred, target, grad, weights);
  const T scale = T(1) / T(pred.size());
  T total = 0;
  for (Eigen::Index b = 0; b < pred.cols(); ++b) {
    const T w = weights ? (*weights)(b) : T(1);
    T column = 0;
    for (Eigen::Index i = 0; i < pred.rows(); ++i) {
      T dl;
      column += elementwise(pred(i, b) - target(i, b), dl);
      grad(i, b) = w * scale * dl;
    }
    total += w * column;
  }
  return total * scale;
}

template <typename T> auto squared() {
  return [](T d, T& dl) { dl = T(2) * d; return d * d; };
}
template <typename T> auto huber(T delta) {
  if (!(delta > T(0))) fail("huber_loss: delta must be positive, got ", delta);
  return [delta](T d, T& dl) {
    const T a = std::abs(d);
    if (a <= delta) { dl = d; return T(0.5) * d * d; }
    dl = d > 0 ? delta : -delta;
    return delta * (a - T(0.5) * delta);
  };
}
template <typename T> auto smooth_l1(T beta) {
  if (!(beta > T(0))) fail("smooth_l1_loss: beta must be positive, got ", beta);
  return [beta](T d, T& dl) {
    const T a = std::abs(d);
    if (a < beta) { dl = d / beta; return T(0.5) * d * d / beta; }
    dl = d > 0 ? T(1) : T(-1);
    return a - T(0.5) * beta;
  };
}

}  // namespace

template <typename T> T mse_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, MatRef<T> g) {
  return reduce_mean<T>("mse_loss", p, t, nullptr, g, squared<T>());
}
template <typename T> T mse_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, const ConstWeightsRef<T>& w, MatRef<T> g) {
  return reduce_mean<T>("mse_loss", p, t, &w, g, squared<T>());
}
template <typename T> T huber_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, MatRef<T> g, T delta) {
  return reduce_mean<T>("huber_loss", p, t, nullptr, g, huber<T>(delta));
}
template <typename T>
T huber_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, const ConstWeightsRef<T>& w, MatRef<T> g, T delta) {
  return reduce_mean<T>("huber_loss", p, t, &w, g, huber<T>(delta));
}
template <typename T> T smooth_l1_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, MatRef<T> g, T beta) {
  return reduce_mean<T>("smooth_l1_loss", p, t, nullptr, g, smooth_l1<T>(beta));
}
template <typename T>
T smooth_l1_loss(const ConstMatRef<T>& p, const ConstMatRef<T>& t, const ConstWeightsRef<T>& w, MatRef<T> g, T beta) {
  return reduce_mean<T>("smooth_l1_loss", p, t, &w, g, smooth_l1<T>(beta));
}

#define RLREPRO_NN_LOSSES(T)                                                                                        \
  template T mse_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, MatRef<T>);                                 \
  template T mse_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, const ConstWeightsRef<T>&, MatRef<T>);      \
  template T huber_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, MatRef<T>, T);                            \
  template T huber_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, const ConstWeightsRef<T>&, MatRef<T>, T); \
  template T smooth_l1_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, MatRef<T>, T);                        \
  template T smooth_l1_loss<T>(const ConstMatRef<T>&, const ConstMatRef<T>&, const ConstWeightsRef<T>&, MatRef<T>, T);
RLREPRO_NN_LOSSES(float)
RLREPRO_NN_LOSSES(double)
#undef RLREPRO_NN_LOSSES

}  // namespace rlrepro::nn
