// nn::GemmTally (nn/gemm_tally.hpp): what it counts, where, and that counting changes no result.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "nn/gemm.hpp"
#include "nn/gemm_tally.hpp"

namespace rlrepro::nn {
namespace {

struct Operands {
  std::vector<float> a, b, c;
  Operands(int m, int n, int k) : a(size_t(m) * k + 1), b(size_t(k) * n + 1), c(size_t(m) * n + 1) {
    for (size_t i = 0; i < a.size(); ++i) a[i] = 0.25f * float(int(i % 7) - 3);
    for (size_t i = 0; i < b.size(); ++i) b[i] = 0.5f * float(int(i % 5) - 2);
  }
};

void run(int m, int n, int k, Operands& o) {
  gemm(Trans::no, Trans::no, m, n, k, o.a.data(), std::max(m, 1), o.b.data(), std::max(k, 1), o.c.data(),
       std::max(m, 1), false);
}

TEST(GemmTally, CountsEachCallsFlopsOnlyInsideItsScope) {
  Operands o(40, 30, 20);
  GemmTally tally;
  run(40, 30, 20, o);  // before the scope: not counted
  {
    const ScopedGemmTally on(tally);
    run(40, 30, 20, o);
    run(7, 3, 5, o);
    run(0, 30, 20, o);  // m == 0: a no-op, not a call
    run(9, 4, 0, o);    // k == 0: a call without FLOPs (C = 0)
  }
  run(40, 30, 20, o);  // after the scope: not counted
  EXPECT_EQ(tally.calls, 3);
  EXPECT_EQ(tally.flops, 2.0 * 40 * 30 * 20 + 2.0 * 7 * 3 * 5);  // 2 m n k per call, by hand
  EXPECT_GT(tally.seconds, 0.0);
}

TEST(GemmTally, ANestedScopeCountsIntoItsOwnTallyAndGivesTheOuterOneBack) {
  Operands o(16, 16, 16);
  GemmTally outer, inner;
  {
    const ScopedGemmTally a(outer);
    run(16, 16, 16, o);
    {
      const ScopedGemmTally b(inner);
      run(16, 16, 16, o);
      run(16, 16, 16, o);
    }
    run(16, 16, 16, o);
  }
  EXPECT_EQ(outer.calls, 2);
  EXPECT_EQ(inner.calls, 2);
  EXPECT_EQ(detail::g_gemm_tally, nullptr);
}

TEST(GemmTally, CountingLeavesTheProductBitForBit) {
  const int m = 37, n = 29, k = 53;
  Operands counted(m, n, k), plain(m, n, k);
  GemmTally tally;
  {
    const ScopedGemmTally on(tally);
    run(m, n, k, counted);
  }
  run(m, n, k, plain);
  EXPECT_EQ(std::memcmp(counted.c.data(), plain.c.data(), sizeof(float) * size_t(m) * n), 0);
}

}  // namespace
}  // namespace rlrepro::nn
