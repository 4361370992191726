// The layers' GEMM (nn/gemm.hpp) against two independent computations:
//  - a naive double-precision loop, within the standard forward error bound of a length-k dot
//    product (plus the accumulate and bias additions), times 2:
//      |c - ref| <= 2 (k + 2) eps_f32 (sum_l |a_il b_lj| + |C_old| + |bias_i|)
//  - the documented summation order (gemm.cpp): a sequential std::fma chain over l from C_old or
//    0, then + bias, then ReLU, bit for bit; for m = 1 with column-major op(B), its own documented
//    order (16 lane sums, a fixed tree, the tail), bit for bit.
// Also: nothing outside the m x n block of C is written (sentinels in the leading-dimension
// padding and around the buffers), repeated calls, other alignments and every forced schedule
// give identical bits, ReLU keeps NaN, and threads get the same bits as one thread.
#include "nn/gemm.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace rlrepro::nn {
namespace {

constexpr float kSentinel = -12345.678f;
constexpr double kZero = 0.0;  // +0, compared by its bits

struct Case {
  Trans ta, tb;
  int m, n, k;
  int lda_pad, ldb_pad, ldc_pad;
  bool accumulate, use_bias, relu;
  int offset;  // elements by which A, B, C start past a 64-byte boundary
  bool mask = false;  // the ReLU-backward mask in the epilogue (its own leading dimension m + 3)
};

std::string describe(const Case& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%c%c m=%d n=%d k=%d pads=(%d,%d,%d) acc=%d bias=%d relu=%d off=%d mask=%d",
                c.ta == Trans::no ? 'N' : 'T', c.tb == Trans::no ? 'N' : 'T', c.m, c.n, c.k, c.lda_pad, c.ldb_pad,
                c.ldc_pad, int(c.accumulate), int(c.use_bias), int(c.relu), c.offset, int(c.mask));
  return buf;
}

// 64-byte aligned storage (plus an offset) with sentinel guards on both sides.
struct Buf {
  std::vector<float> store;
  float* p = nullptr;
  size_t n = 0;
  static constexpr size_t kGuard = 64;
  Buf(size_t count, int offset) : n(count) {
    store.assign(count + 2 * kGuard + 32, kSentinel);
    uintptr_t base = reinterpret_cast<uintptr_t>(store.data() + kGuard);
    base = (base + 63) & ~uintptr_t(63);
    p = reinterpret_cast<float*>(base) + offset;
  }
  bool guards_intact() const {
    for (size_t i = 1; i <= kGuard / 2; ++i)
      if (std::memcmp(&p[-long(i)], &kSentinel, 4) != 0) return false;
    for (size_t i = 0; i < kGuard / 2; ++i)
      if (std::memcmp(&p[n + i], &kSentinel, 4) != 0) return false;
    return true;
  }
};

bool padding_intact(const Buf& C, const Case& c, int ldc) {
  for (int j = 0; j < c.n; ++j)
    for (int i = c.m; i < ldc; ++i)
      if (std::memcmp(&C.p[i + size_t(j) * ldc], &kSentinel, 4) != 0) return false;
  return C.guards_intact();
}

// Runs one case; returns "" when it passes, else what failed.
std::string check(const Case& c, std::mt19937& rng) {
  const int a_rows = c.ta == Trans::no ? c.m : c.k, a_cols = c.ta == Trans::no ? c.k : c.m;
  const int b_rows = c.tb == Trans::no ? c.k : c.n, b_cols = c.tb == Trans::no ? c.n : c.k;
  const int lda = std::max(1, a_rows + c.lda_pad), ldb = std::max(1, b_rows + c.ldb_pad), ldc = c.m + c.ldc_pad;
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  Buf A(size_t(lda) * std::max(a_cols, 1), c.offset), B(size_t(ldb) * std::max(b_cols, 1), c.offset);
  Buf C(size_t(ldc) * c.n, c.offset), C0(size_t(ldc) * c.n, 0);
  std::vector<float> bias(c.m);
  for (int j = 0; j < a_cols; ++j)
    for (int i = 0; i < a_rows; ++i) A.p[i + size_t(j) * lda] = U(rng);
  for (int j = 0; j < b_cols; ++j)
    for (int i = 0; i < b_rows; ++i) B.p[i + size_t(j) * ldb] = U(rng);
  for (int j = 0; j < c.n; ++j)
    for (int i = 0; i < c.m; ++i) C.p[i + size_t(j) * ldc] = U(rng);  // the padding stays sentinel
  for (auto& b : bias) b = U(rng);
  // The mask: a third of it negative, some exact zeros (both signs) and NaNs, which must all give +0.
  const int ldm = c.m + 3;
  std::vector<float> mask(size_t(ldm) * c.n, kSentinel);
  for (int j = 0; j < c.n; ++j)
    for (int i = 0; i < c.m; ++i) {
      const unsigned r = rng() % 12;
      mask[i + size_t(j) * ldm] = r == 0 ? 0.f : r == 1 ? -0.f : r == 2 ? std::nanf("") : U(rng) + 0.5f;
    }
  auto kept = [&](int i, int j) { return !c.mask || mask[i + size_t(j) * ldm] > 0.f; };
  std::memcpy(C0.p, C.p, sizeof(float) * C.n);
  auto opA = [&](int i, int l) { return c.ta == Trans::no ? A.p[i + size_t(l) * lda] : A.p[l + size_t(i) * lda]; };
  auto opB = [&](int l, int j) { return c.tb == Trans::no ? B.p[l + size_t(j) * ldb] : B.p[j + size_t(l) * ldb]; };
  const GemmEpilogue ep{c.use_bias ? bias.data() : nullptr, c.relu, c.mask ? mask.data() : nullptr, ldm};
  const GemmEpilogue* epp = (c.use_bias || c.relu || c.mask) ? &ep : nullptr;
  gemm(c.ta, c.tb, c.m, c.n, c.k, A.p, lda, B.p, ldb, C.p, ldc, c.accumulate, epp);

  const double eps = std::numeric_limits<float>::epsilon();
  for (int j = 0; j < c.n; ++j)
    for (int i = 0; i < c.m; ++i) {
      double s = 0, sabs = 0;
      for (int l = 0; l < c.k; ++l) {
        const double p = double(opA(i, l)) * double(opB(l, j));
        s += p;
        sabs += std::fabs(p);
      }
      const double cold = C0.p[i + size_t(j) * ldc];
      if (c.accumulate) s += cold, sabs += std::fabs(cold);
      if (c.use_bias) s += bias[i], sabs += std::fabs(bias[i]);
      if (c.relu) s = s < 0 ? 0 : s;
      const double got = C.p[i + size_t(j) * ldc];
      if (!kept(i, j)) {
        if (std::memcmp(&got, &kZero, sizeof got) != 0)
          return describe(c) + ": C(" + std::to_string(i) + "," + std::to_string(j) + ") = " + std::to_string(got) +
                 " where the mask is not positive (expected +0)";
        continue;
      }
      if (!(std::fabs(got - s) <= 2.0 * (c.k + 2) * eps * sabs + 1e-30))
        return describe(c) + ": C(" + std::to_string(i) + "," + std::to_string(j) + ") = " + std::to_string(got) +
               ", double reference " + std::to_string(s);
    }
  const bool simd = std::strncmp(gemm_backend(), "portable", 8) != 0;
  if (simd && !(c.m == 1 && c.tb == Trans::no))
    for (int j = 0; j < c.n; ++j)
      for (int i = 0; i < c.m; ++i) {
        float v = c.accumulate ? C0.p[i + size_t(j) * ldc] : 0.f;
        for (int l = 0; l < c.k; ++l) v = std::fma(opA(i, l), opB(l, j), v);
        if (c.use_bias) v += bias[i];
        if (c.relu) v = v < 0.f ? 0.f : v;
        if (!kept(i, j)) v = 0.f;
        if (std::memcmp(&v, &C.p[i + size_t(j) * ldc], 4) != 0)
          return describe(c) + ": C(" + std::to_string(i) + "," + std::to_string(j) +
                 ") differs from the sequential-fma order";
      }
  if (simd && c.m == 1 && c.tb == Trans::no)  // the documented order of the m == 1 row (gemm.cpp)
    for (int j = 0; j < c.n; ++j) {
      const int k16 = c.k & ~15;
      float lane[16] = {};
      for (int l = 0; l < k16; ++l) lane[l % 16] = std::fma(opA(0, l), opB(l, j), lane[l % 16]);
      float v[8];
      for (int i = 0; i < 8; ++i) v[i] = lane[i] + lane[i + 8];
      float d = ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]));
      for (int l = k16; l < c.k; ++l) d = std::fma(opA(0, l), opB(l, j), d);
      float out = (c.accumulate ? C0.p[size_t(j) * ldc] : 0.f) + d;
      if (c.use_bias) out += bias[0];
      if (c.relu) out = out < 0.f ? 0.f : out;
      if (!kept(0, j)) out = 0.f;
      if (std::memcmp(&out, &C.p[size_t(j) * ldc], 4) != 0)
        return describe(c) + ": C(0," + std::to_string(j) + ") differs from the m = 1 row's documented order";
    }
  if (!padding_intact(C, c, ldc) || !A.guards_intact() || !B.guards_intact())
    return describe(c) + ": wrote outside the m x n block of C (or into an operand)";
  auto rerun = [&](const float* a, const float* b, int offset, int plan) {
    Buf C2(C.n, offset);
    std::memcpy(C2.p, C0.p, sizeof(float) * C.n);
    detail::gemm_force_plan_for_testing(plan);
    gemm(c.ta, c.tb, c.m, c.n, c.k, a, lda, b, ldb, C2.p, ldc, c.accumulate, epp);
    detail::gemm_force_plan_for_testing(-1);
    return std::memcmp(C2.p, C.p, sizeof(float) * C.n) == 0 && padding_intact(C2, c, ldc);
  };
  if (!rerun(A.p, B.p, c.offset, -1)) return describe(c) + ": a repeated call gives other bits";
  {
    const int off2 = (c.offset + 5) % 16;
    Buf A2(A.n, off2), B2(B.n, off2);
    std::memcpy(A2.p, A.p, sizeof(float) * A.n);
    std::memcpy(B2.p, B.p, sizeof(float) * B.n);
    if (!rerun(A2.p, B2.p, off2, -1)) return describe(c) + ": the result depends on the operands' alignment";
  }
  for (int plan = 0; plan < 8; ++plan)
    if (!rerun(A.p, B.p, c.offset, plan)) return describe(c) + ": forced schedule " + std::to_string(plan) + " differs";
  return "";
}

Trans tr(char c) { return c == 'N' ? Trans::no : Trans::yes; }

// The algorithms' shapes (m x n x k; n is the batch of a forward product).
struct Shape {
  char ta, tb;
  int m, n, k;
};
const Shape kLayerShapes[] = {
    // SAC 256-256 (17 observations + 6 actions), batch 256
    {'N', 'N', 256, 256, 23}, {'N', 'N', 256, 256, 256}, {'N', 'N', 1, 256, 256}, {'N', 'N', 12, 256, 256},
    {'N', 'T', 256, 23, 256}, {'N', 'T', 256, 256, 256}, {'N', 'T', 1, 256, 256}, {'N', 'T', 12, 256, 256},
    {'T', 'N', 256, 256, 256}, {'T', 'N', 256, 256, 1}, {'T', 'N', 256, 256, 12},
    // 64-64 networks, batch 100
    {'N', 'N', 64, 100, 3}, {'N', 'N', 64, 100, 64}, {'N', 'N', 1, 100, 64}, {'N', 'T', 64, 3, 100},
    {'N', 'T', 64, 64, 100}, {'T', 'N', 64, 100, 64},
    // the MinAtar conv net as GEMMs, batch 32
    {'N', 'N', 16, 2048, 36}, {'N', 'N', 128, 32, 1024}, {'N', 'T', 128, 1024, 32}, {'T', 'N', 1024, 32, 128},
    {'N', 'T', 16, 36, 2048}, {'T', 'N', 36, 2048, 16},
    // TD3 / DDPG 400-300
    {'N', 'N', 400, 256, 23}, {'N', 'N', 300, 256, 400}, {'N', 'T', 300, 400, 256}, {'T', 'N', 400, 256, 300},
};

TEST(Gemm, LayerShapesMatchTheDoubleReferenceAndTheSequentialFmaOrder) {
  std::mt19937 rng(12345);
  for (const Shape& s : kLayerShapes)
    for (int variant = 0; variant < 6; ++variant) {
      Case c{tr(s.ta), tr(s.tb), s.m, s.n, s.k, 0, 0, 0, false, false, false, 0};
      if (variant == 1) c.use_bias = c.relu = true;
      if (variant == 2) c.accumulate = true, c.lda_pad = 3, c.ldb_pad = 1, c.ldc_pad = 5, c.offset = 1;
      if (variant == 3) c.accumulate = c.use_bias = c.relu = true, c.ldc_pad = 2, c.offset = 3;
      if (variant == 4) c.mask = true;  // a ReLU's backward, as Sequential fuses it
      if (variant == 5) c.mask = c.accumulate = c.use_bias = c.relu = true, c.ldc_pad = 1, c.offset = 2;
      const std::string why = check(c, rng);
      EXPECT_TRUE(why.empty()) << why;
    }
}

TEST(Gemm, EdgeAndDegenerateSizes) {
  std::mt19937 rng(7);
  // Around both register tiles' edges: 16 x 6 (AVX2) and 32 x 12 (AVX-512).
  for (int m : {1, 2, 7, 12, 16, 17, 31, 32, 33, 48, 65})
    for (int n : {1, 5, 6, 7, 11, 12, 13, 24, 25})
      for (int k : {1, 2, 7, 8, 9, 17})
        for (int t = 0; t < 4; ++t) {
          Case c{t & 1 ? Trans::yes : Trans::no, t & 2 ? Trans::yes : Trans::no, m, n, k, int(rng() % 3),
                 int(rng() % 3), int(rng() % 3), bool(rng() & 1), bool(rng() & 1), bool(rng() & 1),
                 int(rng() % 16)};
          c.mask = rng() % 3 == 0;
          const std::string why = check(c, rng);
          ASSERT_TRUE(why.empty()) << why;
        }
  for (int s : {1, 2, 3, 5, 6, 7, 8, 11, 12, 13, 15, 16, 17, 23, 31, 32, 33, 47, 49})
    for (int t = 0; t < 4; ++t) {
      const Trans ta = t & 1 ? Trans::yes : Trans::no, tb = t & 2 ? Trans::yes : Trans::no;
      for (const Case& c : {Case{ta, tb, 1, s * 7, s * 5, 1, 2, 3, true, true, true, 1},       // m = 1
                            Case{ta, tb, s * 7, 1, s * 5, 0, 0, 0, false, true, false, 2},     // n = 1
                            Case{ta, tb, s * 7, s * 3, 1, 2, 0, 1, true, false, true, 0},    // k = 1
                            Case{ta, tb, 1, s * 7, s * 5, 1, 2, 3, false, false, false, 1, true},  // masked
                            Case{ta, tb, s * 7, s * 3, s * 2, 0, 1, 0, false, false, false, 3, true}}) {
        const std::string why = check(c, rng);
        ASSERT_TRUE(why.empty()) << why;
      }
    }
  // k = 0: C = 0 (or unchanged), then the epilogue.
  for (bool acc : {false, true})
    for (bool ep : {false, true}) {
      const std::string why = check({Trans::no, Trans::no, 9, 4, 0, 0, 0, 1, acc, ep, ep, 0, ep}, rng);
      EXPECT_TRUE(why.empty()) << why;
    }
}

TEST(Gemm, ShapesBeyondOneCacheBlock) {
  // k above one K block (256), m above one M block (256), n above one N block (3072).
  std::mt19937 rng(99);
  std::vector<Case> cases;
  for (int t = 0; t < 4; ++t) {
    const Trans ta = t & 1 ? Trans::yes : Trans::no, tb = t & 2 ? Trans::yes : Trans::no;
    cases.push_back({ta, tb, 37, 29, 700, 1, 1, 1, true, true, true, 1});
    cases.push_back({ta, tb, 1, 70, 1000, 0, 3, 0, false, true, false, 0});
    cases.push_back({ta, tb, 300, 13, 513, 0, 0, 0, false, true, true, 0});
    cases.push_back({ta, tb, 290, 70, 600, 0, 0, 0, false, false, false, 1, true});
  }
  cases.push_back({Trans::no, Trans::no, 600, 40, 70, 1, 0, 2, true, true, true, 0});
  cases.push_back({Trans::yes, Trans::yes, 520, 7, 260, 0, 0, 0, false, true, false, 1});
  cases.push_back({Trans::no, Trans::yes, 20, 3200, 9, 0, 1, 0, true, true, true, 0});
  cases.push_back({Trans::yes, Trans::no, 5, 3100, 30, 1, 0, 1, false, true, true, 0});
  for (const Case& c : cases) {
    const std::string why = check(c, rng);
    EXPECT_TRUE(why.empty()) << why;
  }
}

TEST(Gemm, RandomShapesStridesAndFlags) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> D(1, 300), P(0, 9);
  for (int it = 0; it < 150; ++it) {
    Case c{rng() & 1 ? Trans::yes : Trans::no, rng() & 1 ? Trans::yes : Trans::no, D(rng), D(rng), D(rng), P(rng),
           P(rng), P(rng), bool(rng() & 1), bool(rng() & 1), bool(rng() & 1), int(rng() % 16)};
    if (it % 10 == 0) c.m = 1 + int(rng() % 3);
    if (it % 10 == 1) c.n = 1 + int(rng() % 3);
    if (it % 10 == 2) c.k = 1 + int(rng() % 3);
    c.mask = it % 3 == 0;
    const std::string why = check(c, rng);
    ASSERT_TRUE(why.empty()) << why;
  }
}

TEST(Gemm, ReluGivesExactZerosAndKeepsNaN) {
  const float A[2] = {1.f, 1.f}, Bv[1] = {-2.f}, B[2] = {-2.f, std::nanf("")};
  float C[2] = {7.f, 7.f};
  const GemmEpilogue ep{nullptr, true};
  gemm(Trans::no, Trans::no, 2, 1, 1, A, 2, Bv, 1, C, 2, false, &ep);
  EXPECT_EQ(C[0], 0.f);
  EXPECT_FALSE(std::signbit(C[0]));
  EXPECT_EQ(C[1], 0.f);
  float C2[1] = {0.f};
  gemm(Trans::no, Trans::no, 1, 1, 2, A, 1, B, 2, C2, 1, false, &ep);
  EXPECT_TRUE(std::isnan(C2[0]));
}

TEST(Gemm, ThreadsGetTheBitsOfOneThread) {
  const int m = 200, n = 150, k = 300;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  std::vector<float> A(size_t(m) * k), B(size_t(k) * n), ref(size_t(m) * n);
  for (auto& x : A) x = U(rng);
  for (auto& x : B) x = U(rng);
  gemm(Trans::no, Trans::no, m, n, k, A.data(), m, B.data(), k, ref.data(), m, false);
  std::atomic<int> differing{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      std::vector<float> C(size_t(m) * n);
      for (int rep = 0; rep < 10; ++rep) {
        gemm(Trans::no, Trans::no, m, n, k, A.data(), m, B.data(), k, C.data(), m, false);
        differing += std::memcmp(C.data(), ref.data(), sizeof(float) * C.size()) != 0;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(differing.load(), 0);
}

}  // namespace
}  // namespace rlrepro::nn
