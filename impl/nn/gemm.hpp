#pragma once
// The network layers' matrix products (float): C = op(A) op(B) [+ C], then bias and ReLU fused
// into the epilogue, on our own register-tiled kernel, AVX-512 or AVX2+FMA as the build targets
// (gemm.cpp: blocking, summation order; both give the same bits). Column-major like Eigen's default, so Eigen matrices and Maps pass their data() and
// outer strides. Double-precision networks (gradient tests) stay on Eigen.
namespace rlrepro::nn {

enum class Trans { no, yes };

// Applied after the full K sum: C[i,j] = relu?(C[i,j] + bias[i]), then, where mask is set,
// C[i,j] = mask[i + j*ldmask] > 0 ? C[i,j] : +0 (a ReLU's backward fused into the product that
// gives its output's gradient: mask is the ReLU's output y, m x n; NaN in y gives 0, as
// activation_backward). bias (m values) and mask may be null, relu may be used without bias.
struct GemmEpilogue {
  const float* bias = nullptr;
  bool relu = false;
  const float* mask = nullptr;
  int ldmask = 0;
};

// C (m x n, leading dim ldc) = op(A) * op(B)            when accumulate == false
// C                          = C + op(A) * op(B)        when accumulate == true
// then, if ep: C[i,j] = relu?(C[i,j] + bias[i]), and the mask (above).
// op(A) is m x k; A is stored m x k (lda >= m) when ta == Trans::no, k x m (lda >= k) when yes.
// op(B) is k x n; B is stored k x n (ldb >= k) when tb == Trans::no, n x k (ldb >= n) when yes.
// k == 0 gives C = 0 (or C unchanged when accumulate) before the epilogue. m, n <= 0: no-op.
// The mask may not alias C.
//
// Each thread has its own packing buffers (thread_local, allocated on its first call); no heap
// allocation afterwards. C must not alias A, B or bias. Deterministic: the same binary and the
// same values give the same bits, whatever the pointers' alignment or the leading dimensions.
// A benchmark can count this thread's calls, their FLOPs and their time (nn/gemm_tally.hpp).
void gemm(Trans ta, Trans tb, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
          float* C, int ldc, bool accumulate, const GemmEpilogue* ep = nullptr);

// The code path of this build ("avx512 (zmm, tile 32x12)", "avx2 (ymm, tile 16x6)" or
// "portable (plain loops)"), for
// benchmarks and provenance.
const char* gemm_backend();

namespace detail {
// Test and benchmark hook (process-wide, not thread-safe): -1 = automatic (default); 0..7 forces
// bit0 = A read in place, bit1 = B read in place (where the layout allows it), bit2 = swapped
// schedule, so tests can run every code path on every shape, and `bench update --per-gemm S
// --schedules` can time them. Results must be bit-identical for all settings.
void gemm_force_plan_for_testing(int plan);
}  // namespace detail

}  // namespace rlrepro::nn
