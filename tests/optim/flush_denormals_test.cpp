// The float optimiser steps flush subnormals (optim/flush_denormals.hpp): the parameters come out
// bit for bit as with IEEE subnormals, the moments hold 0 where IEEE arithmetic leaves a subnormal,
// and the caller's floating-point mode is restored. The comparison runs the same optimiser twice
// on the same gradients, once with the flush switched off by the test hook (IEEE arithmetic).
#include "optim/flush_denormals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/rng.hpp"
#include "optim/adam.hpp"
#include "optim/rmsprop.hpp"

namespace rlrepro::optim {
namespace {

using VectorF = Eigen::Matrix<float, Eigen::Dynamic, 1>;

bool subnormal(float x) { return x != 0.f && std::fabs(x) < std::numeric_limits<float>::min(); }

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Gradients as a network gives them to dead units: a normal phase, then exact zeros for a long
// stretch (the moments decay into the subnormal range), then gradients again; a third of the
// parameters stay alive throughout, some with tiny gradients whose squares underflow.
VectorF gradient(int step, int n, Rng& rng) {
  VectorF g(n);
  for (int i = 0; i < n; ++i) {
    const bool alive = i % 3 == 0 || step < 50 || step >= 1500;
    const double scale = (i % 7 == 0) ? 1e-21 : 1.0;
    g[i] = alive ? float(scale * rng.normal(0.0, 1.0)) : 0.f;
  }
  return g;
}

template <typename Opt, typename Moments>
void expect_flush_changes_only_subnormal_moments(Opt flushed, Opt ieee, Moments moments) {
  const int n = 600;
  Rng init(5);
  VectorF p0(n);
  for (int i = 0; i < n; ++i) p0[i] = float(init.normal(0.0, 0.1));
  VectorF p_flushed = p0, p_ieee = p0;
  Rng grads(6);
  int subnormal_moments_seen = 0;
  for (int step = 0; step < 2000; ++step) {
    const VectorF g = gradient(step, n, grads);
    flushed.step(p_flushed, g);
    detail::g_flush_denormals = false;
    ieee.step(p_ieee, g);
    detail::g_flush_denormals = true;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(same_bits(p_flushed[i], p_ieee[i])) << "parameter " << i << ", step " << step;
    for (const auto& [mf, mi] : moments(flushed, ieee))
      for (int i = 0; i < n; ++i) {
        if (subnormal(mi[i])) {
          ++subnormal_moments_seen;
          ASSERT_EQ(mf[i], 0.f) << "moment " << i << ", step " << step;
        } else {
          // A flushed addend (below 2^-126) can reach a normal moment's low bits; the moment's
          // average then carries it with weight at most 1 / (1 - beta) <= 1000 (beta2 0.999).
          ASSERT_LE(std::fabs(double(mf[i]) - double(mi[i])), std::ldexp(1.0, -116)) << "moment " << i << ", step " << step;
        }
      }
  }
  // The comparison covered what it is about: IEEE arithmetic left moments subnormal.
  EXPECT_GT(subnormal_moments_seen, 1000);
}

TEST(FlushDenormals, AdamParametersAreBitIdenticalAndOnlySubnormalMomentsBecomeZero) {
  AdamConfig c;
  c.lr = 1e-3;
  expect_flush_changes_only_subnormal_moments(Adam<float>(600, c), Adam<float>(600, c),
                                              [](const Adam<float>& f, const Adam<float>& i) {
                                                return std::vector<std::pair<VectorF, VectorF>>{
                                                    {f.exp_avg(), i.exp_avg()}, {f.exp_avg_sq(), i.exp_avg_sq()}};
                                              });
}

TEST(FlushDenormals, MinatarRmspropParametersAreBitIdenticalAndOnlySubnormalMomentsBecomeZero) {
  const RmspropConfig c = minatar_dqn_rmsprop(true);
  expect_flush_changes_only_subnormal_moments(Rmsprop<float>(600, c), Rmsprop<float>(600, c),
                                              [](const Rmsprop<float>& f, const Rmsprop<float>& i) {
                                                return std::vector<std::pair<VectorF, VectorF>>{
                                                    {f.square_avg(), i.square_avg()},
                                                    {f.grad_avg(), i.grad_avg()},
                                                    {f.momentum_buffer(), i.momentum_buffer()}};
                                              });
}

TEST(FlushDenormals, IeeeArithmeticLeavesADecayingMomentSubnormalForever) {
  // Why the flush pays: m <- m + 0.1 (0 - m), Adam's first moment under a zero gradient, in plain
  // IEEE float arithmetic (this test's own loop, outside any optimiser step) never reaches zero.
  volatile float m = 1e-3f;
  for (int t = 0; t < 5000; ++t) m = m + 0.1f * (0.f - m);
  EXPECT_TRUE(subnormal(m)) << m;
}

TEST(FlushDenormals, TheScopeRestoresTheCallersMode) {
  // The mode is MXCSR's control bits; bits 0-5 are sticky exception flags that any arithmetic may
  // raise (the step's scalars set the inexact flag), so they are left out of the comparison.
  constexpr unsigned kFlags = 0x3Fu;
  const unsigned before = _mm_getcsr();
  {
    ScopedFlushDenormals flush;
    EXPECT_EQ(_mm_getcsr() & 0x8040u, 0x8040u);
    ScopedFlushDenormals nested(false);  // enable == false leaves the mode alone
    EXPECT_EQ(_mm_getcsr() & 0x8040u, 0x8040u);
  }
  EXPECT_EQ(_mm_getcsr() & ~kFlags, before & ~kFlags);
  {
    ScopedFlushDenormals off(false);
    EXPECT_EQ(_mm_getcsr() & ~kFlags, before & ~kFlags);
  }
  Adam<float> adam(4);
  VectorF p = VectorF::Ones(4), g = VectorF::Ones(4);
  adam.step(p, g);
  EXPECT_EQ(_mm_getcsr() & ~kFlags, before & ~kFlags);
  Rmsprop<float> rmsprop(4);
  rmsprop.step(p, g);
  EXPECT_EQ(_mm_getcsr() & ~kFlags, before & ~kFlags);
}

}  // namespace
}  // namespace rlrepro::optim
