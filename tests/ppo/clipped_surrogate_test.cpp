// The clipped surrogate J(r) = min(r A, clip(r, 1 - eps, 1 + eps) A) and dJ/dr on hand-made
// ratios and advantages, eps = 0.2 (expected values worked out by hand in each comment).
#include "algos/ppo/clipped_surrogate.hpp"

#include <gtest/gtest.h>

namespace rlrepro::algos {
namespace {

void expect_surrogate(double r, double a, double objective, double d_ratio, bool clipped) {
  const SurrogateValue<double> v = clipped_surrogate(r, a, 0.2);
  EXPECT_DOUBLE_EQ(v.objective, objective) << "r " << r << " A " << a;
  EXPECT_DOUBLE_EQ(v.d_ratio, d_ratio) << "r " << r << " A " << a;
  EXPECT_EQ(v.clipped, clipped) << "r " << r << " A " << a;
}

TEST(ClippedSurrogate, InsideTheRangeBothTermsAgree) {
  expect_surrogate(1.1, 2.0, 2.2, 2.0, false);    // min(1.1*2, 1.1*2) = 2.2, dJ/dr = A = 2
  expect_surrogate(0.9, -1.0, -0.9, -1.0, false);  // min(-0.9, -0.9) = -0.9, dJ/dr = A = -1
  expect_surrogate(1.0, 0.5, 0.5, 0.5, false);
}

TEST(ClippedSurrogate, PositiveAdvantageAboveTheRangeIsClippedFlat) {
  // min(1.5*2 = 3.0, 1.2*2 = 2.4) = 2.4 from the clipped term: no gradient.
  expect_surrogate(1.5, 2.0, 2.4, 0.0, true);
}

TEST(ClippedSurrogate, PositiveAdvantageBelowTheRangeKeepsTheGradient) {
  // min(0.5*2 = 1.0, 0.8*2 = 1.6) = 1.0 from the unclipped term: dJ/dr = 2 pulls r back up.
  expect_surrogate(0.5, 2.0, 1.0, 2.0, false);
}

TEST(ClippedSurrogate, NegativeAdvantageBelowTheRangeIsClippedFlat) {
  // min(0.5*-1 = -0.5, 0.8*-1 = -0.8) = -0.8 from the clipped term: no gradient.
  expect_surrogate(0.5, -1.0, -0.8, 0.0, true);
}

TEST(ClippedSurrogate, NegativeAdvantageAboveTheRangeKeepsTheGradient) {
  // min(1.5*-1 = -1.5, 1.2*-1 = -1.2) = -1.5 from the unclipped term: dJ/dr = -1 pulls r back down.
  expect_surrogate(1.5, -1.0, -1.5, -1.0, false);
}

TEST(ClippedSurrogate, FloatMatchesDouble) {
  const SurrogateValue<float> v = clipped_surrogate(1.5f, 2.0f, 0.2f);
  EXPECT_FLOAT_EQ(v.objective, 2.4f);
  EXPECT_EQ(v.d_ratio, 0.0f);
}

}  // namespace
}  // namespace rlrepro::algos
