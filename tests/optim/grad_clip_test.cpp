#include "optim/grad_clip.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "optim/optimizer.hpp"

namespace rlrepro::optim {
namespace {

TEST(GradClip, NormBelowThresholdLeavesGradientsUntouched) {
  Vector<double> g(2);
  g << 3.0, 4.0;  // norm 5
  const Vector<double> before = g;
  EXPECT_DOUBLE_EQ(clip_grad_norm(10.0, g), 5.0);
  EXPECT_EQ(g, before);
}

TEST(GradClip, NormAboveThresholdScalesToMaxNormOverNormPlus1e6) {
  Vector<double> g(2);
  g << 3.0, 4.0;  // norm 5; torch scales by max_norm / (5 + 1e-6)
  EXPECT_DOUBLE_EQ(clip_grad_norm(1.0, g), 5.0);
  const double coef = 1.0 / (5.0 + 1e-6);
  EXPECT_DOUBLE_EQ(g[0], 3.0 * coef);
  EXPECT_DOUBLE_EQ(g[1], 4.0 * coef);
  EXPECT_NEAR(g.norm(), 1.0, 1e-6);
}

TEST(GradClip, SeveralVectorsShareOneGlobalNorm) {
  // Brute force: the global norm is the norm of the concatenation.
  Vector<float> a(3), b(2);
  a << 1, -2, 2;  // squared 9
  b << 0, 4;      // squared 16 -> global norm 5
  Vector<float> flat(5);
  flat << a, b;
  EXPECT_DOUBLE_EQ(global_grad_norm(a, b), static_cast<double>(flat.cast<double>().norm()));
  EXPECT_DOUBLE_EQ(clip_grad_norm(2.5, a, b), 5.0);
  const float coef = static_cast<float>(2.5 / (5.0 + 1e-6));
  EXPECT_FLOAT_EQ(a[1], -2.0f * coef);
  EXPECT_FLOAT_EQ(b[1], 4.0f * coef);
  Vector<float> both(5);
  both << a, b;
  EXPECT_NEAR(both.norm(), 2.5, 1e-5);
}

TEST(GradClip, WorksOnMapsAndSegmentsOfAFlatBuffer) {
  Vector<double> flat(4);
  flat << 6, 8, 0, 0;  // norm 10
  clip_grad_norm(1.0, flat.head(1), Eigen::Map<Vector<double>>(flat.data() + 1, 3));
  EXPECT_NEAR(flat.norm(), 10.0 / (10.0 + 1e-6), 1e-15);
  EXPECT_DOUBLE_EQ(flat[0] / flat[1], 0.75);  // direction kept
}

TEST(GradClip, JustBelowMaxNormIsShrunkLikeTorch) {
  // norm = max_norm - 5e-7 still gives coef = max_norm / (norm + 1e-6) < 1: torch shrinks it too.
  Vector<double> g(1);
  g << 1.0 - 5e-7;
  clip_grad_norm(1.0, g);
  EXPECT_NEAR(g[0], (1.0 - 5e-7) / (1.0 + 5e-7), 1e-15);
}

TEST(GradClip, RejectsNonPositiveMaxNorm) {
  Vector<double> g = Vector<double>::Ones(2);
  EXPECT_THROW(clip_grad_norm(0.0, g), Error);
  EXPECT_THROW(clip_grad_norm(-1.0, g), Error);
}

}  // namespace
}  // namespace rlrepro::optim
