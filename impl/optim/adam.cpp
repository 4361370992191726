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

namespace {

struct AdamFloatScalars {
  float neg_step_size, bias_correction2_sqrt, one_minus_beta1, beta2, one_minus_beta2, eps, weight_decay;
  bool decay, lerp_from_start;
};

// The float step in one pass over p, m, v and g instead of the three of the Eigen expressions in
// Adam::step (m, then v, then p: each pass reloads what the one before stored). Same bits: per
// element the same operations as those expressions compile to, and the same split as Eigen's
// assignment to p (a scalar head up to p's 32-byte alignment, whole packets, a scalar tail), so
// the same elements take Eigen's packet sqrt (its rsqrt estimate refined by a Newton step, see
// Adam::step) and the same ones std::sqrt. (m and v are their own aligned storage, so Eigen's
// passes over them have no head; their arithmetic has no sqrt, and its scalar and packet forms
// compile to the same operations.) GCC contracts a * b + c into one fused multiply-add wherever it
// can (-ffp-contract=fast, its default); which product it fuses decides the bits, so the fused
// multiply-adds are written out here as it forms them in the Eigen expressions (read off their
// disassembly, GCC 12, -O3 -march=native):
//   g' = fma(wd, p, g)              m = fma(1 - beta1, g' - m, m)   or   fma(-(g' - m), 1 - (1 - beta1), g')
//   v  = fma((1 - beta2) g', g', v beta2)                           p = fma(-step, m / (sqrt(v) / bc2 + eps), p)
// Test: Adam.FloatOnePassStepHasTheBitsOfTheThreeEigenPasses (every head length, both forms).
void adam_step_one_pass(float* p, float* m, float* v, const float* g, Eigen::Index n, const AdamFloatScalars& k) {
  namespace ei = Eigen::internal;
  using P = ei::packet_traits<float>::type;
  constexpr Eigen::Index L = sizeof(P) / sizeof(float);
  constexpr int kAlignment = sizeof(P);  // Eigen aligns a packet assignment's body to a whole packet
  const float c1 = 1.f - k.one_minus_beta1;
  auto scalar = [&](Eigen::Index i) {
    const float gi = k.decay ? std::fma(k.weight_decay, p[i], g[i]) : g[i];
    const float mi = k.lerp_from_start ? std::fma(k.one_minus_beta1, gi - m[i], m[i]) : std::fma(-(gi - m[i]), c1, gi);
    const float vi = std::fma(k.one_minus_beta2 * gi, gi, v[i] * k.beta2);
    m[i] = mi;
    v[i] = vi;
    p[i] = std::fma(k.neg_step_size, mi / (std::sqrt(vi) / k.bias_correction2_sqrt + k.eps), p[i]);
  };
  const Eigen::Index start = ei::first_aligned<kAlignment>(p, n);
  const Eigen::Index end = start + (n - start) / L * L;
  for (Eigen::Index i = 0; i < start; ++i) scalar(i);
  const P nss = ei::pset1<P>(k.neg_step_size), bc2s = ei::pset1<P>(k.bias_correction2_sqrt),
          omb1 = ei::pset1<P>(k.one_minus_beta1), b2 = ei::pset1<P>(k.beta2), omb2 = ei::pset1<P>(k.one_minus_beta2),
          eps = ei::pset1<P>(k.eps), wd = ei::pset1<P>(k.weight_decay), pc1 = ei::pset1<P>(c1);
  for (Eigen::Index i = start; i < end; i += L) {
    const P pi = ei::ploadu<P>(p + i);
    const P gi = k.decay ? ei::pmadd(wd, pi, ei::ploadu<P>(g + i)) : ei::ploadu<P>(g + i);
    const P m0 = ei::ploadu<P>(m + i);
    const P mi = k.lerp_from_start ? ei::pmadd(omb1, ei::psub(gi, m0), m0) : ei::pmadd(ei::pnegate(ei::psub(gi, m0)), pc1, gi);
    const P vi = ei::pmadd(ei::pmul(omb2, gi), gi, ei::pmul(ei::ploadu<P>(v + i), b2));
    ei::pstoreu(m + i, mi);
    ei::pstoreu(v + i, vi);
    ei::pstoreu(p + i, ei::pmadd(nss, ei::pdiv(mi, ei::padd(ei::pdiv(ei::psqrt(vi), bc2s), eps)), pi));
  }
  for (Eigen::Index i = end; i < n; ++i) scalar(i);
}

}  // namespace

namespace detail {
bool g_adam_three_passes = false;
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
  if constexpr (std::is_same_v<T, float>) {
    if (!detail::g_adam_three_passes) {
      const AdamFloatScalars k{neg_step_size, bias_correction2_sqrt, one_minus_beta1, beta2, one_minus_beta2, eps,
                               weight_decay, decay, std::abs(one_minus_beta1) < 0.5f};
      adam_step_one_pass(params.data(), exp_avg_.data(), exp_avg_sq_.data(), grads.data(), n, k);
      return;
    }
  }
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
