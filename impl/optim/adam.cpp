#include "optim/adam.hpp"

#include <cmath>
#include <type_traits>

#include "core/error.hpp"
#include "optim/flush_denormals.hpp"

namespace rlrepro::optim {

void validate(const AdamConfig& c, const std::string& owner) {
  if (!(c.lr >= 0.0)) fail(owner, ": lr must be >= 0, got ", c.lr);
  if (!(c.eps >= 0.0)) fail(owner, ": eps must be >= 0, got ", c.eps);
  if (!(c.beta1 >= 0.0 && c.beta1 < 1.0)) fail(owner, ": beta1 must be in [0, 1), got ", c.beta1);
  if (!(c.beta2 >= 0.0 && c.beta2 < 1.0)) fail(owner, ": beta2 must be in [0, 1), got ", c.beta2);
  if (!(c.weight_decay >= 0.0)) fail(owner, ": weight_decay must be >= 0, got ", c.weight_decay);
}

template <typename T>
Adam<T>::Adam(Eigen::Index size, AdamConfig config)
    : config_(config), exp_avg_(Vector<T>::Zero(size)), exp_avg_sq_(Vector<T>::Zero(size)) {
  if (size < 0) fail("Adam: size must be >= 0, got ", size);
  validate(config_);
}

template <typename T>
void Adam<T>::set_learning_rate(double lr) {
  if (!(lr >= 0.0)) fail("Adam: lr must be >= 0, got ", lr);
  config_.lr = lr;
}

template <typename T>
void Adam<T>::step(VectorRef<T> params, const ConstVectorRef<T>& grads) {
  const Eigen::Index n = size();
  if (params.size() != n || grads.size() != n)
    fail("Adam::step: optimiser has ", n, " parameters, got params of size ", params.size(), " and grads of size ",
         grads.size());
  ++step_;
  const double bias_correction1 = 1.0 - std::pow(config_.beta1, static_cast<double>(step_));
  const double bias_correction2 = 1.0 - std::pow(config_.beta2, static_cast<double>(step_));
  // Scalars enter torch's float kernels cast to the tensor's type; so they do here.
  const T neg_step_size = static_cast<T>(-(config_.lr / bias_correction1));
  const T bias_correction2_sqrt = static_cast<T>(std::sqrt(bias_correction2));
  const T one_minus_beta1 = static_cast<T>(1.0 - config_.beta1);
  const T beta2 = static_cast<T>(config_.beta2);
  const T one_minus_beta2 = static_cast<T>(1.0 - config_.beta2);
  const T eps = static_cast<T>(config_.eps);
  const T weight_decay = static_cast<T>(config_.weight_decay);
  const bool decay = config_.weight_decay != 0.0;

  // Whole-vector Eigen array expressions rather than one scalar loop: std::sqrt in a loop keeps
  // GCC from vectorising (errno), and this is ~10x faster at 100k parameters. The operations are
  // torch's, in torch's order, with one exception: in float packets Eigen's sqrt is, under its
  // default EIGEN_FAST_MATH, the CPU's rsqrt estimate refined by one Newton step, not the IEEE
  // square root torch takes. It differs from std::sqrt (by up to 3 ulp) in 41% of 2^20 values
  // from 1e-8 to 4e-3 (the vector's scalar head and tail use std::sqrt). The estimate instruction
  // is specified only to 1.5 x 2^-12 relative error, so its bits may differ between CPU vendors,
  // and with them every curve. Building with EIGEN_FAST_MATH=0 removes both differences and
  // changes every curve.
  // Subnormals flushed from here to the end of the step (the scalars above, bias corrections
  // included, stay IEEE), for float only: the networks' optimisers (flush_denormals.hpp says why
  // and what it changes); the double ones serve the gradient tests and keep IEEE subnormals.
  const ScopedFlushDenormals flush(std::is_same_v<T, float>);
  auto p = params.array();
  auto m = exp_avg_.array();
  auto v = exp_avg_sq_.array();
  auto update_moments = [&](const auto& g) {
    // torch.lerp (aten/src/ATen/native/Lerp.h) switches form at |weight| = 0.5 so that weight 1
    // returns `end` exactly; the form is chosen once for the whole vector.
    if (std::abs(one_minus_beta1) < T(0.5)) m = m + one_minus_beta1 * (g - m);
    else m = g - (g - m) * (T(1) - one_minus_beta1);
    v = v * beta2 + one_minus_beta2 * g * g;  // addcmul: self + value * t1 * t2
  };
  if (decay) update_moments(grads.array() + weight_decay * p);
  else update_moments(grads.array());
  p = p + neg_step_size * (m / (v.sqrt() / bias_correction2_sqrt + eps));  // addcdiv
}

template <typename T>
void Adam<T>::save(ArchiveWriter& out, const std::string& prefix) const {
  out.put_string(prefix + ".type", "adam");
  out.put_u64(prefix + ".step", static_cast<uint64_t>(step_));
  out.put_f64(prefix + ".lr", config_.lr);
  out.put_f64(prefix + ".beta1", config_.beta1);
  out.put_f64(prefix + ".beta2", config_.beta2);
  out.put_f64(prefix + ".eps", config_.eps);
  out.put_f64(prefix + ".weight_decay", config_.weight_decay);
  out.put_array<T>(prefix + ".exp_avg", exp_avg_.data(), {size()});
  out.put_array<T>(prefix + ".exp_avg_sq", exp_avg_sq_.data(), {size()});
}

template <typename T>
void Adam<T>::load(const ArchiveReader& in, const std::string& prefix) {
  const std::string type = in.get_string(prefix + ".type");
  if (type != "adam") fail(in.source_name(), ": entry '", prefix, ".type' is '", type, "', expected 'adam'");
  AdamConfig c;
  c.lr = in.get_f64(prefix + ".lr");
  c.beta1 = in.get_f64(prefix + ".beta1");
  c.beta2 = in.get_f64(prefix + ".beta2");
  c.eps = in.get_f64(prefix + ".eps");
  c.weight_decay = in.get_f64(prefix + ".weight_decay");
  validate(c, cat(in.source_name(), ": Adam state '", prefix, "'"));
  const uint64_t step = in.get_u64(prefix + ".step");
  // Read both moments into scratch first, so a failure half-way leaves this optimiser untouched.
  Vector<T> m(size()), v(size());
  in.get_array<T>(prefix + ".exp_avg", m.data(), {size()});
  in.get_array<T>(prefix + ".exp_avg_sq", v.data(), {size()});
  config_ = c;
  step_ = static_cast<int64_t>(step);
  exp_avg_ = m;  // same size: copies into the existing storage
  exp_avg_sq_ = v;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace rlrepro::optim
