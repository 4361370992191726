#include "nn/fma_peak.hpp"

#include <algorithm>
#include <chrono>

namespace rlrepro::nn {

namespace {

constexpr long kIters = 100'000;

// One call: kIters iterations of independent FMA chains (two FMA ports x 4-cycle latency need 8
// chains in flight; more than that hides any scheduling slack).
void fma_loop() {
#if defined(__AVX512F__)
  // 32 zmm registers: 30 chains + 2 sources.
  asm volatile(
      "vpxord %%zmm30, %%zmm30, %%zmm30\n\t"
      "vpxord %%zmm31, %%zmm31, %%zmm31\n\t"
      "mov %0, %%rcx\n\t"
      "1:\n\t"
#define F(r) "vfmadd231ps %%zmm30, %%zmm31, %%zmm" #r "\n\t"
      F(0) F(1) F(2) F(3) F(4) F(5) F(6) F(7) F(8) F(9) F(10) F(11) F(12) F(13) F(14) F(15) F(16) F(17) F(18)
          F(19) F(20) F(21) F(22) F(23) F(24) F(25) F(26) F(27) F(28) F(29)
#undef F
      "dec %%rcx\n\t"
      "jnz 1b\n\t" ::"r"(kIters)
      : "rcx", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", "xmm11",
        "xmm12", "xmm13", "xmm14", "xmm15", "xmm16", "xmm17", "xmm18", "xmm19", "xmm20", "xmm21", "xmm22", "xmm23",
        "xmm24", "xmm25", "xmm26", "xmm27", "xmm28", "xmm29", "xmm30", "xmm31");
#elif defined(__AVX2__) && defined(__FMA__)
  // 16 ymm registers: 14 chains + 2 sources.
  asm volatile(
      "vxorps %%xmm14, %%xmm14, %%xmm14\n\t"
      "vxorps %%xmm15, %%xmm15, %%xmm15\n\t"
      "mov %0, %%rcx\n\t"
      "1:\n\t"
#define F(r) "vfmadd231ps %%ymm14, %%ymm15, %%ymm" #r "\n\t"
      F(0) F(1) F(2) F(3) F(4) F(5) F(6) F(7) F(8) F(9) F(10) F(11) F(12) F(13)
#undef F
      "dec %%rcx\n\t"
      "jnz 1b\n\t" ::"r"(kIters)
      : "rcx", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", "xmm11",
        "xmm12", "xmm13", "xmm14", "xmm15");
#else
  static volatile float sink;
  float acc[8] = {};
  for (long i = 0; i < kIters; ++i)
    for (auto& a : acc) a = a * 0.999f + 1e-3f;
  sink = acc[0];
#endif
}

// The widest FMA the build targets, since that is what the GEMM kernel (nn/gemm.cpp) uses too.
#if defined(__AVX512F__)
constexpr double kFlopsPerCall = kIters * 30.0 * 16 * 2;
constexpr const char* kWhat = "AVX-512 FMA, 30 independent zmm chains";
#elif defined(__AVX2__) && defined(__FMA__)
constexpr double kFlopsPerCall = kIters * 14.0 * 8 * 2;
constexpr const char* kWhat = "AVX2 FMA, 14 independent ymm chains";
#else
constexpr double kFlopsPerCall = kIters * 8.0 * 2;
constexpr const char* kWhat = "scalar multiply-add (no AVX2+FMA in this build): a lower bound";
#endif

}  // namespace

FmaPeak measure_fma_peak(double seconds, int rounds) {
  using clock = std::chrono::steady_clock;
  fma_loop();
  long calls = 1;
  for (;;) {  // calls per round
    const auto t0 = clock::now();
    for (long i = 0; i < calls; ++i) fma_loop();
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    if (s >= seconds / 4) {
      calls = std::max(1L, long(double(calls) * seconds / s));
      break;
    }
    calls *= 2;
  }
  double best = 1e30;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = clock::now();
    for (long i = 0; i < calls; ++i) fma_loop();
    best = std::min(best, std::chrono::duration<double>(clock::now() - t0).count() / double(calls));
  }
  return {kFlopsPerCall / best / 1e9, kWhat};
}

}  // namespace rlrepro::nn
