#pragma once
// Which kernel the network layers' float products run on (nn/matmul.hpp reads it on every call).
// Training always uses our GEMM (nn/gemm.hpp); Eigen's product, the kernel this project used before
// it, is kept as a switch so that `rlrepro bench update` can time one update on both kernels in the
// same run and print the ratio (the speed-ups behind the cost table, execute/cost_model.cpp).
// A process-wide setting: flip it only where no other thread is computing.
namespace rlrepro::nn {

enum class FloatProducts { gemm, eigen };

namespace detail {
inline FloatProducts g_float_products = FloatProducts::gemm;
}

inline FloatProducts float_products() { return detail::g_float_products; }
inline void set_float_products(FloatProducts k) { detail::g_float_products = k; }

// Sets the kernel for a scope (a benchmark's measurement) and restores the previous one.
class ScopedFloatProducts {
 public:
  explicit ScopedFloatProducts(FloatProducts k) : previous_(float_products()) { set_float_products(k); }
  ~ScopedFloatProducts() { set_float_products(previous_); }
  ScopedFloatProducts(const ScopedFloatProducts&) = delete;
  ScopedFloatProducts& operator=(const ScopedFloatProducts&) = delete;

 private:
  FloatProducts previous_;
};

}  // namespace rlrepro::nn
