// Single-threaded FP32 GEMM of the network layers, GotoBLAS/BLIS structure with a fused epilogue
// (why our own kernel: benchmarks in `rlrepro bench nn`; Eigen's product reaches ~60% of the core's
// FMA peak at these shapes, this one 80-95%).
//
// Structure (see run_problem):  for each NC block of columns, each KC block of depth:
//   [pack B' block into KC x NR micro-panels]   for each MC block of rows:
//   [pack A' block into MR x KC micro-panels]   macro-kernel: for each NR column panel (jr) and
//   each MR row panel (ir): MR x NR register-tile micro-kernel, epilogue on the last KC block.
// "[pack]" is skipped where the operand can be read in place at no loss (choose_plan): op(B)
// column-major is always read in place (broadcast loads from NR columns), small or little-reused
// operands too. A schedule decision (normal vs "swapped", C^T = op(B)^T op(A)^T with transposed C
// tiles) picks the better register-tile fill for small m (e.g. NT 12 x 256 x 256).
// Register tile: AVX-512F 32 x 12 (zmm) where the build targets AVX-512 (-march=native on such a
// machine), else AVX2+FMA 16 x 6 (ymm). n-edge tiles have their own exact width (no wasted FMAs,
// no temporary tile), m-edge tiles use partial (masked) loads/stores. Packing, the transposed C
// tiles and the m == 1 path use ymm code in both builds. The two tiles perform the same
// per-element operation sequence (below), so both builds give the same bits.
//
// ---------------------------------------------------------------------------------------------
// Summation order (determinism contract)
// ---------------------------------------------------------------------------------------------
// For every element, in every path except the m == 1 / tb == no path below:
//     c = accumulate ? C_old[i,j] : 0
//     for l = 0, 1, ..., k-1:  c = fma(opA(i,l), opB(l,j), c)        (one rounding per step)
//     if ep: c = c + bias[i];  if relu: c = (c < 0 ? 0 : c)            (NaN propagates)
//     if mask: c = (mask[i,j] > 0 ? c : +0)        (a select: the kept values' bits are untouched)
// i.e. a strictly sequential FMA chain over l, exactly as a naive loop with std::fma would do it.
// KC blocking does not change it: between K blocks the partial sum is stored to C and re-loaded
// as the start of the next chain, which is exact. Packing or not, normal or swapped schedule
// (fma(a,b,c) == fma(b,a,c)) and tile width all perform this same operation sequence per
// element, and zero padding only touches rows/columns that are never stored. The schedule choice
// may look at shapes, strides and even pointer alignment, but never changes the arithmetic, so
// results depend only on the input values and (m, n, k, op) - not on lda/ldb/ldc, alignment,
// timing or call history. The tests force every schedule on every shape and compare bits.
//
// m == 1 with tb == no (a critic's output row times a column-major B: n dot products over contiguous
// B columns): c_j = (accumulate ? C_old : 0) + dot_j, where dot_j is computed as 16 lane partial
// sums (lane r sums l == r mod 16, sequentially in l, over l < k16 = k & ~15), combined by a fixed
// tree, then the tail l = k16..k-1 added sequentially with FMA. Order depends only on k.
//
// The portable path (no AVX2+FMA) uses the sequential order above but with whatever the compiler
// emits for c += a*b (separate multiply and add without FMA hardware), so its bits differ from the
// SIMD build; it is deterministic for a given binary.
// ---------------------------------------------------------------------------------------------
#include "nn/gemm.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

#include "nn/gemm_tally.hpp"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define RLREPRO_GEMM_SIMD 1
#else
#define RLREPRO_GEMM_SIMD 0
#endif

namespace rlrepro::nn {

namespace {

inline float relu_scalar(float x) { return x < 0.f ? 0.f : x; }  // same as max_ps(0, x)

// Portable path for builds without AVX2+FMA (plain loops, same per-element order).
[[maybe_unused]] void gemm_portable(Trans ta, Trans tb, int m, int n, int k, const float* A,
                                    long lda, const float* B, long ldb, float* C, long ldc,
                                    bool accumulate, const GemmEpilogue* ep) {
  for (int j = 0; j < n; ++j) {
    float* c = C + j * ldc;
    if (!accumulate)
      for (int i = 0; i < m; ++i) c[i] = 0.f;
    for (int l = 0; l < k; ++l) {
      const float b = (tb == Trans::no) ? B[l + j * ldb] : B[j + l * ldb];
      if (ta == Trans::no) {
        const float* a = A + l * lda;
        for (int i = 0; i < m; ++i) c[i] += a[i] * b;
      } else {
        for (int i = 0; i < m; ++i) c[i] += A[l + i * lda] * b;
      }
    }
    if (ep) {
      for (int i = 0; i < m; ++i) {
        float v = c[i];
        if (ep->bias) v += ep->bias[i];
        if (ep->relu) v = relu_scalar(v);
        c[i] = v;
      }
    }
  }
}

#if RLREPRO_GEMM_SIMD

// ---------------------------------------------------------------------------------------------
// Vector traits and register tile
// ---------------------------------------------------------------------------------------------
#if defined(__AVX512F__)
struct V {
  using T = __m512;
  static constexpr int L = 16;
  static T load(const float* p) { return _mm512_load_ps(p); }
  static T loadu(const float* p) { return _mm512_loadu_ps(p); }
  static void storeu(float* p, T v) { _mm512_storeu_ps(p, v); }
  static T zero() { return _mm512_setzero_ps(); }
  static T bcast(const float* p) { return _mm512_set1_ps(*p); }  // vbroadcastss zmm, m32
  static T fma(T a, T b, T c) { return _mm512_fmadd_ps(a, b, c); }
  static T add(T a, T b) { return _mm512_add_ps(a, b); }
  static T relu(T x) { return _mm512_max_ps(_mm512_setzero_ps(), x); }  // NaN in x propagates
  // x where y > 0, else +0 (y NaN: +0), the select of activation_backward.
  static T keep_where_positive(T x, T y) {
    return _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(y, _mm512_setzero_ps(), _CMP_GT_OQ), x);
  }
  // First n lanes (0 <= n <= L); masked-off lanes are neither read nor written (AVX-512 masked
  // stores are single instructions, unlike AVX2's microcoded vmaskmovps).
  static __mmask16 mask(int n) { return __mmask16((1u << n) - 1u); }
  static T load_n(const float* p, int n) { return _mm512_maskz_loadu_ps(mask(n), p); }
  static void store_n(float* p, T v, int n) { _mm512_mask_storeu_ps(p, mask(n), v); }
};
// 32 zmm registers: 2 x 12 = 24 accumulators + 2 A vectors + 1 broadcast = 27. Per k step: 24
// FMAs (12 cycles at 2 zmm FMA/cycle) vs 2 loads + 12 broadcast loads; 24 independent chains
// >= 4-cycle latency x 2 ports.
constexpr int MRV = 2, NR = 12;
constexpr const char* kBackend = "avx512 (zmm, tile 32x12)";
#else
struct V {
  using T = __m256;
  static constexpr int L = 8;
  static T load(const float* p) { return _mm256_load_ps(p); }
  static T loadu(const float* p) { return _mm256_loadu_ps(p); }
  static void storeu(float* p, T v) { _mm256_storeu_ps(p, v); }
  static T zero() { return _mm256_setzero_ps(); }
  static T bcast(const float* p) { return _mm256_broadcast_ss(p); }
  static T fma(T a, T b, T c) { return _mm256_fmadd_ps(a, b, c); }
  static T add(T a, T b) { return _mm256_add_ps(a, b); }
  static T relu(T x) { return _mm256_max_ps(_mm256_setzero_ps(), x); }  // NaN in x propagates
  // x where y > 0, else +0 (y NaN: +0), the select of activation_backward.
  static T keep_where_positive(T x, T y) { return _mm256_and_ps(x, _mm256_cmp_ps(y, _mm256_setzero_ps(), _CMP_GT_OQ)); }
  // First n lanes (0 <= n <= L); masked-off lanes are neither read nor written.
  static T load_n(const float* p, int n);
  static void store_n(float* p, T v, int n);
};
// 16 ymm registers: 2 x 6 = 12 accumulators + 2 A vectors + 1 broadcast = 15. Per k step: 12 FMAs
// (6 cycles at 2 FMA/cycle on Zen 3 / Haswell+) vs 2 loads + 6 broadcast loads (<= 3 cycles on
// 2-3 load ports); 12 independent chains >= 4-cycle latency x 2 ports.
constexpr int MRV = 2, NR = 6;
constexpr const char* kBackend = "avx2 (ymm, tile 16x6)";
#endif

constexpr int MR = MRV * V::L;

// Cache blocking.
//  KC: depth of one packed panel pass. The B micro-panel (KC x NR: 6 KiB for 256x6, 12 KiB for
//      256x12) stays in L1 (32-48 KiB) while A micro-panels (MR x KC: 16 or 32 KiB) stream through
//      it from L2. 256 also keeps C-tile reload traffic per FMA small (1 load+store per 256 FMAs).
//  MC: rows of the packed A block, which lives in L2 (MC x KC x 4 B = 256 KiB: half of Zen 3's
//      512 KiB L2), leaving room for the B panel and C tiles.
//      Multiple of MR (16). 256 also covers the common layer widths in one block.
//  NC: columns of the packed B block (KC x NC x 4 B = 3 MiB, in L3). Multiple of NR (6 or 12).
constexpr int KC = 256;
constexpr int MC = 256;
constexpr int NC = 3072;
static_assert(MC % MR == 0 && NC % NR == 0, "blocking must be multiples of the register tile");

// Packing buffers, one set per thread, allocated on that thread's first call. The +64 floats of
// slack absorb the overlapping 8-float stores of the pack routines at the end of the buffer.
struct Buffers {
  float* a = nullptr;
  float* b = nullptr;
  Buffers() {
    a = static_cast<float*>(std::aligned_alloc(64, sizeof(float) * (size_t(MC) * KC + 64)));
    b = static_cast<float*>(std::aligned_alloc(64, sizeof(float) * (size_t(KC) * NC + 64)));
    if (!a || !b) throw std::bad_alloc();
  }
  ~Buffers() {
    std::free(a);
    std::free(b);
  }
  Buffers(const Buffers&) = delete;
  Buffers& operator=(const Buffers&) = delete;
};
Buffers& buffers() {
  thread_local Buffers bufs;
  return bufs;
}

// ---------------------------------------------------------------------------------------------
// Packing. A panel of width W (MR for A, NR for B) is stored as dst[p*W + j], p < kc, j < W,
// value src[j*sw + p*sk] for j < w and 0 for w <= j < W (zero padding of edge panels).
// Stores are 8-float vectors that may run past the row end (when W % 8 != 0) into the next row /
// next panel / buffer slack; the order of the stores guarantees those spills are overwritten
// by the correct values later (rows ascending; chunks within a row in the order noted below).
// ---------------------------------------------------------------------------------------------
alignas(32) const int32_t kMaskSrc[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};
inline __m256i mask_first(int n) {  // lanes < n set, n in [0, 8]
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskSrc + 8 - n));
}

inline void transpose8(__m256 r[8]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]);
  const __m256 t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]);
  const __m256 t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]);
  const __m256 t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]);
  const __m256 t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 s0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 s6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 s7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
  r[0] = _mm256_permute2f128_ps(s0, s4, 0x20);
  r[1] = _mm256_permute2f128_ps(s1, s5, 0x20);
  r[2] = _mm256_permute2f128_ps(s2, s6, 0x20);
  r[3] = _mm256_permute2f128_ps(s3, s7, 0x20);
  r[4] = _mm256_permute2f128_ps(s0, s4, 0x31);
  r[5] = _mm256_permute2f128_ps(s1, s5, 0x31);
  r[6] = _mm256_permute2f128_ps(s2, s6, 0x31);
  r[7] = _mm256_permute2f128_ps(s3, s7, 0x31);
}

// sw == 1: the panel's width direction is contiguous in memory (e.g. A with ta == no).
// Chunks ascending within a row: a chunk's spill lands in the next row, written afterwards.
template <int W>
void pack_direct(float* __restrict dst, const float* __restrict src, int kc, int w, long sk) {
  constexpr int nchunk = (W + 7) / 8;
  if (w == W && W % 8 == 0) {
    for (int p = 0; p < kc; ++p) {
      const float* s = src + p * sk;
#pragma GCC unroll 4
      for (int c = 0; c < nchunk; ++c) _mm256_storeu_ps(dst + c * 8, _mm256_loadu_ps(s + c * 8));
      dst += W;
    }
    return;
  }
  __m256i mask[nchunk];
  for (int c = 0; c < nchunk; ++c) mask[c] = mask_first(std::clamp(w - 8 * c, 0, 8));
  for (int p = 0; p < kc; ++p) {
    const float* s = src + p * sk;
#pragma GCC unroll 4
    for (int c = 0; c < nchunk; ++c)
      _mm256_storeu_ps(dst + c * 8, _mm256_maskload_ps(s + c * 8, mask[c]));
    dst += W;
  }
}

// sk == 1: the depth (k) direction is contiguous (e.g. B with tb == no, A with ta == yes):
// 8 x 8 register transposes. Chunks descending within a row block: the spill of chunk c into the
// next row is overwritten by chunk c-1 of that row (or by the next row block / the next panel).
template <int W>
void pack_transpose(float* __restrict dst, const float* __restrict src, int kc, int w, long sw) {
  constexpr int nchunk = (W + 7) / 8;
  const int kc8 = kc & ~7;
  for (int p = 0; p < kc8; p += 8) {
    for (int c = nchunk - 1; c >= 0; --c) {
      __m256 r[8];
#pragma GCC unroll 8
      for (int jj = 0; jj < 8; ++jj) {
        const int j = 8 * c + jj;
        r[jj] = (j < w) ? _mm256_loadu_ps(src + j * sw + p) : _mm256_setzero_ps();
      }
      transpose8(r);
#pragma GCC unroll 8
      for (int pp = 0; pp < 8; ++pp) _mm256_storeu_ps(dst + (p + pp) * W + 8 * c, r[pp]);
    }
  }
  for (int p = kc8; p < kc; ++p) {
    for (int j = 0; j < w; ++j) dst[p * W + j] = src[j * sw + p];
    for (int j = w; j < W; ++j) dst[p * W + j] = 0.f;
  }
}

template <int W>
void pack_panel(float* dst, const float* src, int kc, int w, long sw, long sk) {
  if (sw == 1 || w == 1) {
    pack_direct<W>(dst, src, kc, w, sk);
  } else if (sk == 1) {
    pack_transpose<W>(dst, src, kc, w, sw);
  } else {  // not produced by gemm(), kept for completeness
    for (int p = 0; p < kc; ++p)
      for (int j = 0; j < W; ++j) dst[p * W + j] = (j < w) ? src[j * sw + p * sk] : 0.f;
  }
}

// Copy one full row of W contiguous floats (no masks, no spill).
template <int W>
inline void copy_row(float* __restrict d, const float* __restrict s) {
  int j = 0;
#pragma GCC unroll 4
  for (; j + 8 <= W; j += 8) _mm256_storeu_ps(d + j, _mm256_loadu_ps(s + j));
  if constexpr (W % 8 >= 4) {
    _mm_storeu_ps(d + j, _mm_loadu_ps(s + j));
    j += 4;
  }
  if constexpr (W % 4 >= 2) {
    _mm_storel_pi(reinterpret_cast<__m64*>(d + j),
                  _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(s + j)));
    j += 2;
  }
  if constexpr (W % 2) d[j] = s[j];
}

// All panels of a block of `width` columns: panel q (width min(W, width - q*W)) goes to
// dst + q*W*kc from src + q*W*sw. For the direct layout (sw == 1) several panels are filled per
// pass over k so that each source row is read as one contiguous run of ~64 floats (whole cache
// lines) instead of W floats per pass - with a power-of-two stride, W-float reads per panel pass
// keep re-fetching the same lines from L2 (measured 0.8 -> 0.5 cycles/element for W = 6).
template <int W>
void pack_block(float* dst, const float* src, int kc, int width, long sw, long sk) {
  const int full = width / W;
  int q = 0;
  if (sw == 1 && W > 1) {
    constexpr int G = (64 / W) > 0 ? (64 / W) : 1;
    while (q < full) {
      const int qn = std::min(G, full - q);
      for (int p = 0; p < kc; ++p) {
        const float* s = src + long(q) * W + p * sk;
        float* d = dst + long(q) * W * kc + p * W;
        for (int g = 0; g < qn; ++g) copy_row<W>(d + long(g) * W * kc, s + g * W);
      }
      q += qn;
    }
  }
  for (; q * W < width; ++q)
    pack_panel<W>(dst + long(q) * W * kc, src + long(q) * W * sw, kc, std::min(W, width - q * W),
                  sw, sk);
}

// ---------------------------------------------------------------------------------------------
// Partial vectors. vmaskmovps *stores* are microcoded on Zen 3 (measured ~13 cycles each, vs
// 0.4 for a plain store), so partial stores are split into 4/2/1-float stores; masked loads are
// cheap and are used as is.
// ---------------------------------------------------------------------------------------------
inline __m256 load8_n(const float* p, int n) {  // n in [0, 8]
  return n >= 8 ? _mm256_loadu_ps(p) : _mm256_maskload_ps(p, mask_first(n));
}
inline void store8_n(float* p, __m256 v, int n) {  // n in [0, 8]
  if (n >= 8) {
    _mm256_storeu_ps(p, v);
    return;
  }
  __m128 x = _mm256_castps256_ps128(v);
  if (n & 4) {
    _mm_storeu_ps(p, x);
    x = _mm256_extractf128_ps(v, 1);
    p += 4;
  }
  if (n & 2) {
    _mm_storel_pi(reinterpret_cast<__m64*>(p), x);
    x = _mm_movehl_ps(x, x);
    p += 2;
  }
  if (n & 1) _mm_store_ss(p, x);
}
#if !defined(__AVX512F__)
inline V::T V::load_n(const float* p, int n) { return load8_n(p, n); }
inline void V::store_n(float* p, T v, int n) { store8_n(p, v, n); }
#endif

// Transposed C tile (swapped schedule): t is the MR x NRx tile of C' in column-major order
// (t[j*MR + i]), and C'(i, j) lives at c[j + i*ldc], i.e. each tile row i is NRx contiguous floats
// of one column of the real C. Moved with 8 x 8 register transposes; rows i >= mr untouched.
template <int ROWS, int NRx>
inline void store_tile_transposed(float* c, long ldc, const float* t, int mr) {
  for (int i0 = 0; i0 < mr; i0 += 8) {
    const int ni = std::min(8, mr - i0);
    for (int j0 = 0; j0 < NRx; j0 += 8) {
      const int nj = std::min(8, NRx - j0);
      __m256 r[8];
#pragma GCC unroll 8
      for (int jj = 0; jj < 8; ++jj)
        r[jj] = jj < nj ? _mm256_load_ps(t + (j0 + jj) * ROWS + i0) : _mm256_setzero_ps();
      transpose8(r);
      for (int ii = 0; ii < ni; ++ii) store8_n(c + j0 + (i0 + ii) * ldc, r[ii], nj);
    }
  }
}
template <int ROWS, int NRx>
inline void load_tile_transposed(float* t, const float* c, long ldc, int mr) {
  for (int i0 = 0; i0 < ROWS; i0 += 8) {
    const int ni = std::clamp(mr - i0, 0, 8);
    for (int j0 = 0; j0 < NRx; j0 += 8) {
      const int nj = std::min(8, NRx - j0);
      __m256 r[8];
#pragma GCC unroll 8
      for (int ii = 0; ii < 8; ++ii)
        r[ii] = ii < ni ? load8_n(c + j0 + (i0 + ii) * ldc, nj) : _mm256_setzero_ps();
      transpose8(r);
      for (int jj = 0; jj < nj; ++jj) _mm256_store_ps(t + (j0 + jj) * ROWS + i0, r[jj]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Micro-kernel: one (PV*MR) x NRx tile of C' (NRx <= NR: n-edge tiles get their own
// instantiation, so there is no temporary tile and no wasted FMA in the n direction):
//     acc = (flags & kLoadC) ? C' : 0;  for p < kc: acc += a_p * b_p^T;  [+ bias] [relu];  C' = acc
// a_p: PV row panels; panel u's MR floats at a + u*a_ps + p*as (packed: as == MR, a_ps == MR*kc;
//      in place: as == lda, a_ps == MR).
// b_p: NRx floats at b + p*bs + j (kBMode 0: packed panel, bs == NR, or row-contiguous op(B)),
//      or at b + p + j*bs (kBMode 1: column-contiguous op(B) read in place).
// PV == 2 (two row panels at once) is used for narrow n-edge tiles (NRx <= 3), where MRV*NRx
// accumulators would be too few independent FMA chains (need >= 4-cycle latency x 2 ports = 8).
// Rows >= mr (m edge) are neither loaded nor stored (their packed A rows are zero).
// kTransC: C' is the transpose of the real C (swapped schedule); bias is then per column of C'.
// kMask (normal schedule only): the ReLU-backward mask, laid out like C (mask + j*ldm).
// ---------------------------------------------------------------------------------------------
enum : unsigned { kLoadC = 1, kBias = 2, kRelu = 4, kMask = 8 };

template <int PV, int NRx, int kBMode, bool kTransC>
__attribute__((always_inline)) inline void tile(int kc, const float* __restrict a, long as,
                                                long a_ps, const float* __restrict b, long bs,
                                                float* __restrict c, long ldc, int mr,
                                                unsigned flags, const float* __restrict bias,
                                                const float* __restrict mask, long ldm) {
  using T = typename V::T;
  constexpr int L = V::L;
  constexpr int NV = PV * MRV;   // row vectors in the tile
  constexpr int ROWS = PV * MR;  // rows in the tile
  T acc[NV][NRx];
  if (flags & kLoadC) {
    if constexpr (kTransC) {
      alignas(64) float t[ROWS * NRx];
      load_tile_transposed<ROWS, NRx>(t, c, ldc, mr);
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v) acc[v][j] = V::load(t + j * ROWS + v * L);
    } else if (mr == ROWS) {
      const float* cj = c;  // running pointer, see the store below
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j) {
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v) acc[v][j] = V::loadu(cj + v * L);
        cj += ldc;
      }
    } else {
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v)
          acc[v][j] = V::load_n(c + j * ldc + v * L, std::clamp(mr - v * L, 0, L));
    }
  } else {
#pragma GCC unroll 16
    for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) acc[v][j] = V::zero();
  }
  if constexpr (PV == 1) {
    // Registers at NRx = NR: MRV*NR accumulators + MRV A vectors + 1 broadcast (15 of 16 ymm,
    // 27 of 32 zmm).
#pragma GCC unroll 4
    for (int p = 0; p < kc; ++p) {
      T av[NV];
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) av[v] = V::loadu(a + v * L);
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j) {
        const T bj = V::bcast(kBMode == 0 ? b + j : b + j * bs);
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v) acc[v][j] = V::fma(av[v], bj, acc[v][j]);
      }
      a += as;
      b += (kBMode == 0 ? bs : 1);
    }
  } else {
    // Narrow tile (NRx <= 3): broadcasts first, then one A vector at a time:
    // NV*NRx (<= 12) accumulators + NRx broadcasts + 1 A vector <= 16 registers.
#pragma GCC unroll 2
    for (int p = 0; p < kc; ++p) {
      T bv[NRx];
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j) bv[j] = V::bcast(kBMode == 0 ? b + j : b + j * bs);
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) {
        const T av = V::loadu(a + (v / MRV) * a_ps + (v % MRV) * L);
#pragma GCC unroll 16
        for (int j = 0; j < NRx; ++j) acc[v][j] = V::fma(av, bv[j], acc[v][j]);
      }
      a += as;
      b += (kBMode == 0 ? bs : 1);
    }
  }
  if (flags & kBias) {
    if constexpr (kTransC) {
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j) {
        const T bj = V::bcast(bias + j);
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v) acc[v][j] = V::add(acc[v][j], bj);
      }
    } else {
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) {
        const T bv = (mr == ROWS) ? V::loadu(bias + v * L)
                                  : V::load_n(bias + v * L, std::clamp(mr - v * L, 0, L));
#pragma GCC unroll 16
        for (int j = 0; j < NRx; ++j) acc[v][j] = V::add(acc[v][j], bv);
      }
    }
  }
  if (flags & kRelu) {
#pragma GCC unroll 16
    for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) acc[v][j] = V::relu(acc[v][j]);
  }
  if constexpr (!kTransC) {
    if (flags & kMask) {
      const float* mj = mask;
#pragma GCC unroll 16
      for (int j = 0; j < NRx; ++j) {
#pragma GCC unroll 8
        for (int v = 0; v < NV; ++v) {
          const T y = (mr == ROWS) ? V::loadu(mj + v * L) : V::load_n(mj + v * L, std::clamp(mr - v * L, 0, L));
          acc[v][j] = V::keep_where_positive(acc[v][j], y);
        }
        mj += ldm;
      }
    }
  }
  if constexpr (kTransC) {
    alignas(64) float t[ROWS * NRx];
#pragma GCC unroll 16
    for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) V::storeu(t + j * ROWS + v * L, acc[v][j]);
    store_tile_transposed<ROWS, NRx>(c, ldc, t, mr);
  } else if (mr == ROWS) {
    // Running column pointer: with c + j*ldc GCC keeps NRx precomputed offsets, spilled to the
    // stack and reloaded per store.
    float* cj = c;
#pragma GCC unroll 16
    for (int j = 0; j < NRx; ++j) {
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v) V::storeu(cj + v * L, acc[v][j]);
      cj += ldc;
    }
  } else {
#pragma GCC unroll 16
    for (int j = 0; j < NRx; ++j)
#pragma GCC unroll 8
      for (int v = 0; v < NV; ++v)
        V::store_n(c + j * ldc + v * L, acc[v][j], std::clamp(mr - v * L, 0, L));
  }
}

// Macro-kernel: n_jr column panels of B' (stride b_ps) against all row panels of the A' block,
// jr outer / ir inner, so the B' micro-panel (KC x NR) stays in L1 while the A' block streams
// from L2. One call per block and tile width, so the prologue (address set-up, register saves) is
// not paid per tile: it is comparable to the FMA work when k is small (k = 3 .. 23).
// n_full full row panels start at a (stride a_ps); an optional m-edge panel of mr_edge rows is
// read from a_edge (always packed, zero padded).
template <int NRx, int kBMode, bool kTransC>
__attribute__((noinline)) void kernel(int kc, const float* a0, long as, long a_ps, int n_full,
                                      const float* a_edge, int mr_edge, const float* b, long bs,
                                      long b_ps, int n_jr, float* c0, long ldc, unsigned flags,
                                      const float* bias0, const float* mask0, long ldm) {
  const long c_ps = kTransC ? MR * ldc : MR;  // next row panel of C'
  const long c_js = kTransC ? NRx : NRx * ldc;  // next column panel of C'
  const long bias_ps = (kTransC || !(flags & kBias)) ? 0 : MR;
  const long bias_js = (kTransC && (flags & kBias)) ? NRx : 0;
  const long mask_ps = (flags & kMask) ? MR : 0, mask_js = (flags & kMask) ? NRx * ldm : 0;
  for (int jr = 0; jr < n_jr; ++jr) {
    const float* a = a0;
    float* c = c0;
    const float* bias = bias0;
    const float* mask = mask0;
    int q = 0;
    if constexpr (NRx * MRV < 8) {
      for (; q + 2 <= n_full; q += 2) {
        tile<2, NRx, kBMode, kTransC>(kc, a, as, a_ps, b, bs, c, ldc, 2 * MR, flags, bias, mask, ldm);
        a += 2 * a_ps;
        c += 2 * c_ps;
        bias += 2 * bias_ps;
        mask += 2 * mask_ps;
      }
    }
    for (; q < n_full; ++q) {
      tile<1, NRx, kBMode, kTransC>(kc, a, as, a_ps, b, bs, c, ldc, MR, flags, bias, mask, ldm);
      a += a_ps;
      c += c_ps;
      bias += bias_ps;
      mask += mask_ps;
    }
    if (mr_edge)
      tile<1, NRx, kBMode, kTransC>(kc, a_edge, MR, 0, b, bs, c, ldc, mr_edge, flags, bias, mask, ldm);
    b += b_ps;
    c0 += c_js;
    bias0 += bias_js;
    mask0 += mask_js;
  }
}

using KernelFn = void (*)(int, const float*, long, long, int, const float*, int, const float*,
                          long, long, int, float*, long, unsigned, const float*, const float*, long);
template <int kBMode, bool kTransC, int... I>
constexpr std::array<KernelFn, NR> make_kernels(std::integer_sequence<int, I...>) {
  return {{&kernel<I + 1, kBMode, kTransC>...}};
}
// kKernels[b_mode][trans_c][nr - 1]
const std::array<KernelFn, NR> kKernels[2][2] = {
    {make_kernels<0, false>(std::make_integer_sequence<int, NR>{}),
     make_kernels<0, true>(std::make_integer_sequence<int, NR>{})},
    {make_kernels<1, false>(std::make_integer_sequence<int, NR>{}),
     make_kernels<1, true>(std::make_integer_sequence<int, NR>{})}};

// ---------------------------------------------------------------------------------------------
// Driver on an abstract problem C' (M x N) = A' (M x K) * B' (K x N), with element strides, so
// that the "swapped" schedule C^T = op(B)^T op(A)^T reuses the same code.
// ---------------------------------------------------------------------------------------------
struct View {
  const float* p;
  long rs, cs;  // element (r, c) at p[r*rs + c*cs]
};

struct Problem {
  int M, N, K;
  View A, B;
  float* C;
  long ldc;
  bool trans_c;  // C'(r, c) at C[c + r*ldc] (swapped) instead of C[r + c*ldc]
  bool accumulate;
  const float* bias;  // nullptr, or per C' row (normal) / per C' column (swapped)
  bool relu;
  const float* mask;  // nullptr, or the ReLU-backward mask laid out like C (normal schedule only)
  long ldm;
};

// Whether each operand is read in place (no packing). A in place needs A'.rs == 1 (MR-vector
// loads); B in place needs B'.rs == 1 or B'.cs == 1 (broadcast loads).
struct Plan {
  bool direct_a, direct_b;
};

void run_problem(const Problem& P, Plan plan) {
  Buffers& buf = buffers();
  const int b_mode_direct = (P.B.cs == 1) ? 0 : 1;
  const long b_stride_direct = (P.B.cs == 1) ? P.B.rs : P.B.cs;
  for (int jc = 0; jc < P.N; jc += NC) {
    const int nc = std::min(NC, P.N - jc);
    for (int pc = 0; pc < P.K; pc += KC) {
      const int kc = std::min(KC, P.K - pc);
      const bool first = (pc == 0), last = (pc + kc == P.K);
      unsigned flags = (P.accumulate || !first) ? kLoadC : 0u;
      if (last && P.bias) flags |= kBias;
      if (last && P.relu) flags |= kRelu;
      if (last && P.mask) flags |= kMask;
      if (!plan.direct_b)  // pack B'(pc:pc+kc, jc:jc+nc) into NR-wide micro-panels
        pack_block<NR>(buf.b, P.B.p + long(pc) * P.B.rs + long(jc) * P.B.cs, kc, nc, P.B.cs,
                       P.B.rs);
      for (int ic = 0; ic < P.M; ic += MC) {
        const int mc = std::min(MC, P.M - ic);
        // Pack A'(ic:ic+mc, pc:pc+kc) into MR-tall micro-panels (in place: only the edge panel,
        // whose rows beyond M must read as zero).
        if (!plan.direct_a) {
          pack_block<MR>(buf.a, P.A.p + long(ic) * P.A.rs + long(pc) * P.A.cs, kc, mc, P.A.rs,
                         P.A.cs);
        } else if (mc % MR) {
          const int ir = mc / MR * MR;
          pack_panel<MR>(buf.a + long(ir) * kc, P.A.p + long(ic + ir) + long(pc) * P.A.cs, kc,
                         mc - ir, 1, P.A.cs);
        }
        const int n_full = mc / MR, mr_edge = mc % MR;
        const float* ap = plan.direct_a ? P.A.p + ic + long(pc) * P.A.cs : buf.a;
        const long as = plan.direct_a ? P.A.cs : MR;
        const long a_ps = plan.direct_a ? MR : long(MR) * kc;
        const float* a_edge = buf.a + long(n_full) * MR * kc;
        // Full-width column panels in one call, then the n-edge panel (its own tile width).
        for (int jr = 0; jr < nc;) {
          const int nr = std::min(NR, nc - jr);
          const int n_jr = (nr == NR) ? nc / NR : 1;
          const int j0 = jc + jr;
          const float* bp;
          long bs, b_ps;
          int b_mode;
          if (plan.direct_b) {
            bp = P.B.p + long(pc) * P.B.rs + long(j0) * P.B.cs;
            bs = b_stride_direct;
            b_mode = b_mode_direct;
            b_ps = NR * P.B.cs;
          } else {
            bp = buf.b + long(jr) * kc;
            bs = NR;
            b_mode = 0;
            b_ps = long(NR) * kc;
          }
          float* c = P.trans_c ? P.C + j0 + long(ic) * P.ldc : P.C + ic + long(j0) * P.ldc;
          const float* bias = (flags & kBias) ? P.bias + (P.trans_c ? j0 : ic) : nullptr;
          const float* mask = (flags & kMask) ? P.mask + ic + long(j0) * P.ldm : nullptr;
          kKernels[b_mode][P.trans_c][nr - 1](kc, ap, as, a_ps, n_full, a_edge, mr_edge, bp, bs,
                                               b_ps, n_jr, c, P.ldc, flags, bias, mask, P.ldm);
          jr += n_jr * nr;
        }
      }
    }
  }
}

int g_force_plan = -1;  // test hook, see gemm_force_plan_for_testing()

// Rough cycle model used to pick the schedule (normal vs swapped). Constants measured on Zen 3
// (per element for packing: the copies are L2/L3-bandwidth bound, not instruction bound), but the
// transposed C tiles' on the Zen 5 of issue 23: 8 x 8 register transposes per 8 columns, about
// 300 cycles per 12-column tile each way. (At 50 per tile, the Zen 3 figure, the products of a
// weight gradient, NT 256 x 256 x 256 accumulating, ran swapped at ~160 GFLOP/s where the normal
// schedule reaches ~180, and so did the TN products of the critics' column subsets.)
constexpr double kCycPerK = MRV * NR / 2.0;  // FMAs per k step / 2 FMA ports
constexpr double kTileCost = 20;             // call, C load/store, epilogue, per tile and K block
constexpr double kTransColCost = 25;         // extra per column of a transposed C store (and load)
constexpr double kPackCost = 0.5;            // cycles per packed element (copy or transpose)

double estimate(const Problem& P, Plan pl) {
  const double tm = (P.M + MR - 1) / MR, tn = (P.N + NR - 1) / NR, kb = (P.K + KC - 1) / KC;
  const double trans = P.trans_c ? kTransColCost * std::min(P.N, NR) * (P.accumulate || kb > 1 ? 2 : 1) : 0;
  double cyc = tm * tn * (P.K * kCycPerK + kb * (kTileCost + trans));
  if (!pl.direct_b) cyc += double(P.K) * P.N * kPackCost;
  if (!pl.direct_a) cyc += double(P.M) * P.K * kPackCost * ((P.N + NC - 1) / NC);
  return cyc;
}

// Which operands to read in place. Packing costs ~0.5 cycle per element; its benefits are
// contiguous, line-aligned streams. Measured on Zen 3:
//  - B' column-contiguous (op(B) col-major, broadcast kernel mode 1): the NR columns of a
//    micro-panel are NR contiguous runs, as good as a packed panel -> always in place.
//  - B' row-contiguous (op(B) stored transposed): in place reads NR floats per row from kc
//    different rows (kc cache lines per micro-panel). On Zen 3 that lost to packing unless the
//    panel was reused by <= 2 row panels or small; on the Zen 5 of issue 23 (48 KiB L1) it wins
//    on every layer shape measured, by 3-10% at NT 256 x 256 x 256 and 64 x 64 x 100 (every
//    schedule timed in one process, round-robin: the weight gradients dW = dY X^T of the SAC,
//    Pendulum, MinAtar and TD3 shapes) -> always in place.
//  - A' in place: unaligned A costs cache-line-split loads on every reuse (-20% at 256^3), so only
//    when little reused (N <= 48: packing would cost > 10% there), small, or vector-aligned with
//    lda close to M (then as good as packed, and the A copy is saved: +4% on NT 256^3).
Plan choose_plan(const Problem& P) {
  const bool a_ok = P.A.rs == 1, b_ok = P.B.rs == 1 || P.B.cs == 1;
  if (g_force_plan >= 0) return Plan{a_ok && (g_force_plan & 1), b_ok && (g_force_plan & 2)};
  Plan pl;
  // Vector-aligned and nearly contiguous (lda close to M, so no cache-set conflicts): every A
  // load is then as good as from a packed panel. (The plan only changes where operands are read
  // from, never the arithmetic, so choosing by alignment keeps results alignment-independent.)
  const bool a_aligned = reinterpret_cast<uintptr_t>(P.A.p) % (sizeof(float) * V::L) == 0 &&
                         P.A.cs % V::L == 0 && P.A.cs <= P.M + 64;
  pl.direct_a = a_ok && (P.N <= 48 || double(P.M) * P.K <= 16384 || a_aligned);
  pl.direct_b = b_ok;
  return pl;
}

// ---------------------------------------------------------------------------------------------
// m == 1: C(0, j) for j < n, a_l = opA(0, l). Memory-bound GEMV; the register tile would waste
// MR-1 of MR rows.
// ---------------------------------------------------------------------------------------------
inline float hsum8(__m256 v) {  // fixed tree: (0+4,1+5,2+6,3+7) -> pairs -> one
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 s2 = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(s2, _mm_movehdup_ps(s2)));
}

void gemm_row(int n, int k, const float* a, long as, const float* B, long ldb, bool tb,
              float* C, long ldc, bool accumulate, const float* bias, bool relu) {
  const float bias0 = bias ? bias[0] : 0.f;
  auto finish = [&](float v) {
    if (bias) v += bias0;
    if (relu) v = relu_scalar(v);
    return v;
  };
  if (tb) {
    // B(l, j) = B[j + l*ldb]: vectorise over j, sequential FMA chain over l (standard order).
    // 64 columns per block = 8 independent chains (FMA latency 4 x 2 ports).
    constexpr int JB = 64;
    for (int j0 = 0; j0 < n; j0 += JB) {
      const int nb = std::min(JB, n - j0);
      alignas(32) float t[JB];
      for (int j = 0; j < JB; ++j) t[j] = (j < nb && accumulate) ? C[(j0 + j) * ldc] : 0.f;
      __m256 acc[8];
      __m256i mask[8];
      for (int v = 0; v < 8; ++v) {
        acc[v] = _mm256_load_ps(t + 8 * v);
        mask[v] = mask_first(std::clamp(nb - 8 * v, 0, 8));
      }
      for (int l = 0; l < k; ++l) {
        const __m256 al = _mm256_broadcast_ss(a + l * as);
        const float* b = B + j0 + long(l) * ldb;
        if (nb == JB) {
#pragma GCC unroll 8
          for (int v = 0; v < 8; ++v) acc[v] = _mm256_fmadd_ps(al, _mm256_loadu_ps(b + 8 * v), acc[v]);
        } else {
#pragma GCC unroll 8
          for (int v = 0; v < 8; ++v)
            acc[v] = _mm256_fmadd_ps(al, _mm256_maskload_ps(b + 8 * v, mask[v]), acc[v]);
        }
      }
      for (int v = 0; v < 8; ++v) _mm256_store_ps(t + 8 * v, acc[v]);
      for (int j = 0; j < nb; ++j) C[(j0 + j) * ldc] = finish(t[j]);
    }
    return;
  }
  // B(l, j) = B[l + j*ldb]: n dot products over contiguous columns.
  const float* ac = a;
  if (as != 1) {  // gather the strided row of A once (k <= MC*KC checked by the caller)
    float* g = buffers().a;
    for (int l = 0; l < k; ++l) g[l] = a[l * as];
    ac = g;
  }
  const int k16 = k & ~15;
  auto dot_tail = [&](const float* b, float s) {
    for (int l = k16; l < k; ++l) s = std::fma(ac[l], b[l], s);
    return s;
  };
  int j = 0;
  for (; j + 4 <= n; j += 4) {  // 4 columns x 2 half-lanes = 8 independent chains
    const float* b0 = B + long(j) * ldb;
    const float* b1 = b0 + ldb;
    const float* b2 = b1 + ldb;
    const float* b3 = b2 + ldb;
    __m256 s00 = _mm256_setzero_ps(), s01 = s00, s10 = s00, s11 = s00, s20 = s00, s21 = s00,
           s30 = s00, s31 = s00;
    for (int l = 0; l < k16; l += 16) {
      const __m256 a0 = _mm256_loadu_ps(ac + l), a1 = _mm256_loadu_ps(ac + l + 8);
      s00 = _mm256_fmadd_ps(a0, _mm256_loadu_ps(b0 + l), s00);
      s01 = _mm256_fmadd_ps(a1, _mm256_loadu_ps(b0 + l + 8), s01);
      s10 = _mm256_fmadd_ps(a0, _mm256_loadu_ps(b1 + l), s10);
      s11 = _mm256_fmadd_ps(a1, _mm256_loadu_ps(b1 + l + 8), s11);
      s20 = _mm256_fmadd_ps(a0, _mm256_loadu_ps(b2 + l), s20);
      s21 = _mm256_fmadd_ps(a1, _mm256_loadu_ps(b2 + l + 8), s21);
      s30 = _mm256_fmadd_ps(a0, _mm256_loadu_ps(b3 + l), s30);
      s31 = _mm256_fmadd_ps(a1, _mm256_loadu_ps(b3 + l + 8), s31);
    }
    const float d[4] = {dot_tail(b0, hsum8(_mm256_add_ps(s00, s01))),
                        dot_tail(b1, hsum8(_mm256_add_ps(s10, s11))),
                        dot_tail(b2, hsum8(_mm256_add_ps(s20, s21))),
                        dot_tail(b3, hsum8(_mm256_add_ps(s30, s31)))};
    for (int q = 0; q < 4; ++q) {
      float* c = C + long(j + q) * ldc;
      *c = finish((accumulate ? *c : 0.f) + d[q]);
    }
  }
  for (; j < n; ++j) {  // same per-column order as above
    const float* b0 = B + long(j) * ldb;
    __m256 s0 = _mm256_setzero_ps(), s1 = s0;
    for (int l = 0; l < k16; l += 16) {
      s0 = _mm256_fmadd_ps(_mm256_loadu_ps(ac + l), _mm256_loadu_ps(b0 + l), s0);
      s1 = _mm256_fmadd_ps(_mm256_loadu_ps(ac + l + 8), _mm256_loadu_ps(b0 + l + 8), s1);
    }
    float* c = C + long(j) * ldc;
    *c = finish((accumulate ? *c : 0.f) + dot_tail(b0, hsum8(_mm256_add_ps(s0, s1))));
  }
}

#endif  // RLREPRO_GEMM_SIMD

}  // namespace

namespace detail {
void gemm_force_plan_for_testing(int plan) {
#if RLREPRO_GEMM_SIMD
  g_force_plan = plan;
#else
  (void)plan;
#endif
}
}  // namespace detail

const char* gemm_backend() {
#if RLREPRO_GEMM_SIMD
  return kBackend;
#else
  return "portable (plain loops)";
#endif
}

namespace {

// The mask of the epilogue as a pass of its own, where the kernel does not fuse it (the m == 1
// row, k == 0, the swapped schedule, the portable build): the same select, so the same bits.
void apply_mask(int m, int n, float* C, long ldc, const float* mask, long ldm) {
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      if (!(mask[i + j * ldm] > 0.f)) C[i + j * ldc] = 0.f;
}

void gemm_untallied(Trans ta, Trans tb, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
                    float* C, int ldc, bool accumulate, const GemmEpilogue* ep) {
  if (m <= 0 || n <= 0) return;
  const float* bias = ep ? ep->bias : nullptr;
  const bool relu = ep && ep->relu;
  const float* mask = ep ? ep->mask : nullptr;
  const long ldm = ep ? ep->ldmask : 0;
  if (k <= 0) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < m; ++i) {
        float v = accumulate ? C[i + long(j) * ldc] : 0.f;
        if (bias) v += bias[i];
        if (relu) v = relu_scalar(v);
        C[i + long(j) * ldc] = v;
      }
    }
    if (mask) apply_mask(m, n, C, ldc, mask, ldm);
    return;
  }
#if RLREPRO_GEMM_SIMD
  // op(A)(i, l) and op(B)(l, j) as strided views.
  const View a = (ta == Trans::no) ? View{A, 1, lda} : View{A, lda, 1};
  const View b = (tb == Trans::no) ? View{B, 1, ldb} : View{B, ldb, 1};
  if (m == 1 && (tb == Trans::yes || k <= MC * KC)) {
    gemm_row(n, k, A, a.cs, B, ldb, tb == Trans::yes, C, ldc, accumulate, bias, relu);
    if (mask) apply_mask(m, n, C, ldc, mask, ldm);
    return;
  }
  // Normal schedule: vectors along m (C columns). Swapped: C^T = op(B)^T op(A)^T, vectors along
  // n, C written through transposed tiles - better when m is small (e.g. 12 x 256: 12 rows fill
  // 75% of a 16-row tile, but 2 full 6-column tiles). Same products, same order, same bits.
  // (Filled field by field: GCC 12 zero-fills the braced aggregates with `rep stos`, which
  // alone cost ~25 ns per call - a third of the whole call for the smallest shapes.)
  Problem Pn, Ps;
  Pn.M = m, Pn.N = n, Pn.K = k, Pn.A = a, Pn.B = b, Pn.trans_c = false;
  Ps.M = n, Ps.N = m, Ps.K = k, Ps.A = View{b.p, b.cs, b.rs}, Ps.B = View{a.p, a.cs, a.rs};
  Ps.trans_c = true;
  for (Problem* P : {&Pn, &Ps}) {
    P->C = C, P->ldc = ldc, P->accumulate = accumulate, P->bias = bias, P->relu = relu;
  }
  Pn.mask = mask, Pn.ldm = ldm, Ps.mask = nullptr, Ps.ldm = 0;
  const Plan pn = choose_plan(Pn), ps = choose_plan(Ps);
  bool swap = estimate(Ps, ps) < estimate(Pn, pn);
  if (g_force_plan >= 0) swap = (g_force_plan & 4) != 0;
  if (swap) {
    run_problem(Ps, ps);
    if (mask) apply_mask(m, n, C, ldc, mask, ldm);
  } else {
    run_problem(Pn, pn);
  }
#else
  gemm_portable(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, ep);
  if (mask) apply_mask(m, n, C, ldc, mask, ldm);
#endif
}

}  // namespace

void gemm(Trans ta, Trans tb, int m, int n, int k, const float* A, int lda, const float* B, int ldb,
          float* C, int ldc, bool accumulate, const GemmEpilogue* ep) {
  GemmTally* tally = detail::g_gemm_tally;
  if (!tally) {
    gemm_untallied(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, ep);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  gemm_untallied(ta, tb, m, n, k, A, lda, B, ldb, C, ldc, accumulate, ep);
  tally->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (m > 0 && n > 0) {
    tally->flops += 2.0 * m * n * std::max(k, 0);
    ++tally->calls;
  }
}

}  // namespace rlrepro::nn
