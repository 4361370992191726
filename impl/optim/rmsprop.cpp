#include "optim/rmsprop.hpp"

#include <cmath>
#include <type_traits>

#include "core/error.hpp"
#include "optim/flush_denormals.hpp"

namespace rlrepro::optim {

RmspropConfig minatar_dqn_rmsprop(bool with_momentum) {
  RmspropConfig c;
  c.lr = 2.5e-4;       // STEP_SIZE
  c.alpha = 0.95;      // SQUARED_GRAD_MOMENTUM
  c.eps = 0.01;        // MIN_SQUARED_GRAD
  c.centered = true;
  c.momentum = with_momentum ? 0.95 : 0.0;  // GRAD_MOMENTUM
  return c;
}

void validate(const RmspropConfig& c, const std::string& owner) {
  if (!(c.lr >= 0.0)) fail(owner, ": lr must be >= 0, got ", c.lr);
  if (!(c.eps >= 0.0)) fail(owner, ": eps must be >= 0, got ", c.eps);
  if (!(c.alpha >= 0.0 && c.alpha <= 1.0)) fail(owner, ": alpha must be in [0, 1], got ", c.alpha);
  if (!(c.momentum >= 0.0)) fail(owner, ": momentum must be >= 0, got ", c.momentum);
  if (!(c.weight_decay >= 0.0)) fail(owner, ": weight_decay must be >= 0, got ", c.weight_decay);
}

template <typename T>
Rmsprop<T>::Rmsprop(Eigen::Index size, RmspropConfig config)
    : config_(config),
      square_avg_(Vector<T>::Zero(size)),
      grad_avg_(Vector<T>::Zero(size)),
      momentum_buffer_(Vector<T>::Zero(size)) {
  if (size < 0) fail("RMSprop: size must be >= 0, got ", size);
  validate(config_);
}

template <typename T>
void Rmsprop<T>::set_learning_rate(double lr) {
  if (!(lr >= 0.0)) fail("RMSprop: lr must be >= 0, got ", lr);
  config_.lr = lr;
}

template <typename T>
void Rmsprop<T>::step(VectorRef<T> params, const ConstVectorRef<T>& grads) {
  const Eigen::Index n = size();
  if (params.size() != n || grads.size() != n)
    fail("RMSprop::step: optimiser has ", n, " parameters, got params of size ", params.size(), " and grads of size ",
         grads.size());
  ++step_;
  const T alpha = static_cast<T>(config_.alpha);
  const T one_minus_alpha = static_cast<T>(1.0 - config_.alpha);
  const T eps = static_cast<T>(config_.eps);
  const T neg_lr = static_cast<T>(-config_.lr);
  const T momentum = static_cast<T>(config_.momentum);
  const T weight_decay = static_cast<T>(config_.weight_decay);
  const bool decay = config_.weight_decay != 0.0;
  const bool centered = config_.centered;
  const bool use_momentum = config_.momentum > 0.0;

  // Whole-vector Eigen array expressions, as in adam.cpp (a scalar loop with std::sqrt does not
  // vectorise). The denominator is recomputed inside the parameter update instead of being stored,
  // so no scratch vector is needed; it is the same arithmetic.
  // Subnormals flushed from here to the end of the step (the scalars above stay IEEE), for float
  // only: the networks' optimisers (flush_denormals.hpp says why and what it changes); the double
  // ones serve the gradient tests and keep IEEE subnormals.
  const ScopedFlushDenormals flush(std::is_same_v<T, float>);
  auto p = params.array();
  auto v = square_avg_.array();
  auto a = grad_avg_.array();
  auto b = momentum_buffer_.array();
  auto apply = [&](const auto& g) {
    v = v * alpha + one_minus_alpha * g * g;  // addcmul
    auto descend = [&](const auto& denom) {
      if (use_momentum) {
        b = b * momentum + g / denom;  // addcdiv with value 1
        p = p + neg_lr * b;            // param.add_(buf, alpha=-lr)
      } else {
        p = p + neg_lr * (g / denom);  // addcdiv
      }
    };
    // The float packets' sqrt is Eigen's EIGEN_FAST_MATH estimate, as in Adam (adam.cpp says why it
    // matters).
    if (centered) {
      if (std::abs(one_minus_alpha) < T(0.5)) a = a + one_minus_alpha * (g - a);  // torch.lerp's two forms
      else a = g - (g - a) * (T(1) - one_minus_alpha);
      descend((v + T(-1) * a * a).max(T(0)).sqrt() + eps);
    } else {
      descend(v.sqrt() + eps);
    }
  };
  if (decay) apply(grads.array() + weight_decay * p);
  else apply(grads.array());
}

template <typename T>
void Rmsprop<T>::save(ArchiveWriter& out, const std::string& prefix) const {
  out.put_string(prefix + ".type", "rmsprop");
  out.put_u64(prefix + ".step", static_cast<uint64_t>(step_));
  out.put_f64(prefix + ".lr", config_.lr);
  out.put_f64(prefix + ".alpha", config_.alpha);
  out.put_f64(prefix + ".eps", config_.eps);
  out.put_f64(prefix + ".weight_decay", config_.weight_decay);
  out.put_f64(prefix + ".momentum", config_.momentum);
  out.put_u64(prefix + ".centered", config_.centered ? 1 : 0);
  out.put_array<T>(prefix + ".square_avg", square_avg_.data(), {size()});
  out.put_array<T>(prefix + ".grad_avg", grad_avg_.data(), {size()});
  out.put_array<T>(prefix + ".momentum_buffer", momentum_buffer_.data(), {size()});
}

template <typename T>
void Rmsprop<T>::load(const ArchiveReader& in, const std::string& prefix) {
  const std::string type = in.get_string(prefix + ".type");
  if (type != "rmsprop") fail(in.source_name(), ": entry '", prefix, ".type' is '", type, "', expected 'rmsprop'");
  RmspropConfig c;
  c.lr = in.get_f64(prefix + ".lr");
  c.alpha = in.get_f64(prefix + ".alpha");
  c.eps = in.get_f64(prefix + ".eps");
  c.weight_decay = in.get_f64(prefix + ".weight_decay");
  c.momentum = in.get_f64(prefix + ".momentum");
  const uint64_t centered = in.get_u64(prefix + ".centered");
  if (centered > 1) fail(in.source_name(), ": entry '", prefix, ".centered' is ", centered, ", expected 0 or 1");
  c.centered = centered == 1;
  validate(c, cat(in.source_name(), ": RMSprop state '", prefix, "'"));
  const uint64_t step = in.get_u64(prefix + ".step");
  Vector<T> v(size()), a(size()), b(size());
  in.get_array<T>(prefix + ".square_avg", v.data(), {size()});
  in.get_array<T>(prefix + ".grad_avg", a.data(), {size()});
  in.get_array<T>(prefix + ".momentum_buffer", b.data(), {size()});
  config_ = c;
  step_ = static_cast<int64_t>(step);
  square_avg_ = v;
  grad_avg_ = a;
  momentum_buffer_ = b;
}

template class Rmsprop<float>;
template class Rmsprop<double>;

}  // namespace rlrepro::optim
