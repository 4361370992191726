#pragma once
// The machine's single-core FP32 peak, measured: a loop of independent fused multiply-adds on
// registers only (no memory traffic, nothing the compiler can fold), as wide as this build's
// vectors. Benchmarks print every GEMM and update figure as a fraction of it.
namespace rlrepro::nn {

struct FmaPeak {
  double gflops = 0;       // best of the timed rounds
  const char* what = "";   // "AVX-512 FMA, 30 independent zmm chains", ...
};

// Best of `rounds` rounds of about `seconds` each.
FmaPeak measure_fma_peak(double seconds = 0.2, int rounds = 5);

}  // namespace rlrepro::nn
