#pragma once
// Flush-to-zero and denormals-are-zero for the float optimiser steps, restored on scope exit.
//
// Why: the moments of a parameter whose gradient is exactly zero for a long time (the weights into
// a dead ReLU unit, or from MinAtar's mostly-empty input planes) decay into the subnormal range and
// stay there: m <- m + 0.1 (0 - m) leaves m = k 2^-149 unchanged for k <= 4, because 0.1 m rounds to
// zero. Arithmetic on subnormals takes a slow path on x86 cores, which made Adam a fifth of a
// MinAtar DQN update (`perf record` of `rlrepro bench train --algo d3qn --env MinAtar-Breakout-v0`).
//
// What it changes: only values below 2^-126 (1.2e-38), and in the optimiser's arithmetic alone (the
// GEMMs and everything else keep IEEE subnormals). A parameter moves by lr m / (sqrt(v) / sqrt(1 -
// beta2^t) + eps) (Adam) or lr g / (sqrt(v) + eps) (RMSprop), eps >= 1e-8, so a flushed value
// changes that move by less than lr 2^-126 / eps <= 2^-99 (lr <= 1): below half a unit in the last
// place of any parameter above 2^-75 in magnitude, so a parameter's bits can change only where its
// exact update lies that close to a rounding boundary (odds about 2^-99 / ulp(p) per parameter and
// step: 2^-66 for |p| near 1e-3).
// Eigen's fast packet sqrt already returns 0 for a subnormal v. The moments (in checkpoints) hold 0
// where they held a subnormal and may differ from IEEE ones by less than 2^-116 elsewhere (a
// flushed addend carried by their averages). tests/optim/flush_denormals_test.cpp checks both.
#include <cstdint>

#if defined(__SSE__)
#include <immintrin.h>
#endif

namespace rlrepro::optim {

namespace detail {
// Test hook (process-wide, not thread-safe): false makes the scope below leave MXCSR alone, so a
// test can run the same steps with IEEE subnormals and compare.
inline bool g_flush_denormals = true;
}  // namespace detail

class ScopedFlushDenormals {
 public:
#if defined(__SSE__)
  // enable == false leaves the mode alone (e.g. for double optimisers).
  explicit ScopedFlushDenormals(bool enable = true) : saved_(_mm_getcsr()) {
    if (enable && detail::g_flush_denormals) _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero);
  }
  ~ScopedFlushDenormals() { _mm_setcsr(saved_); }
#else
  explicit ScopedFlushDenormals(bool = true) {}
#endif
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
#if defined(__SSE__)
  static constexpr uint32_t kFlushToZero = 0x8000;      // MXCSR bit 15 (FTZ)
  static constexpr uint32_t kDenormalsAreZero = 0x0040;  // MXCSR bit 6 (DAZ)
  uint32_t saved_;
#endif
};

}  // namespace rlrepro::optim
