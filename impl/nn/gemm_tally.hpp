#pragma once
// Time spent inside nn::gemm on this thread, for benchmarks: `rlrepro bench update` runs a round of
// updates with a tally on and prints which share of an update its GEMMs take and at what rate they
// run there, beside their rate alone. Off (no tally) by default: gemm() then pays one predictable
// branch per call. With a tally on, each call also reads the steady clock twice (tens of ns).
// Products on Eigen's kernel (nn/float_products.hpp) do not pass through gemm() and are not counted.
namespace rlrepro::nn {

struct GemmTally {
  double seconds = 0;    // wall time inside gemm()
  double flops = 0;      // 2 m n k per call
  long long calls = 0;   // calls with m, n > 0
};

namespace detail {
inline thread_local GemmTally* g_gemm_tally = nullptr;
}

// Counts this thread's gemm() calls into `tally` for a scope and restores the previous tally.
class ScopedGemmTally {
 public:
  explicit ScopedGemmTally(GemmTally& tally) : previous_(detail::g_gemm_tally) { detail::g_gemm_tally = &tally; }
  ~ScopedGemmTally() { detail::g_gemm_tally = previous_; }
  ScopedGemmTally(const ScopedGemmTally&) = delete;
  ScopedGemmTally& operator=(const ScopedGemmTally&) = delete;

 private:
  GemmTally* previous_;
};

}  // namespace rlrepro::nn
