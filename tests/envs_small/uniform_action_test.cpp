// The one uniform action sampler (envs/env.hpp): within a Box's bounds with the moments of a
// uniform law, uniform over Discrete(n), and an error rather than a stand-in range for an
// infinite bound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "envs/env.hpp"

namespace rlrepro {
namespace {

TEST(UniformAction, BoxSamplesAreInsideTheBoundsWithTheUniformLawsMeanAndVariance) {
  Vec low(2), high(2);
  low << -2.0, 0.0;
  high << 2.0, 0.5;
  const Space box = Space::box(low, high);
  Rng rng(7);
  Vec a;
  const int n = 40000;
  double sum[2] = {0, 0}, sq[2] = {0, 0};
  for (int k = 0; k < n; ++k) {
    sample_uniform_action(box, rng, a);
    ASSERT_EQ(a.size(), 2);
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(a[i], low[i]);
      ASSERT_LE(a[i], high[i]);
      sum[i] += a[i];
      sq[i] += a[i] * a[i];
    }
  }
  for (int i = 0; i < 2; ++i) {
    // Uniform(l, h): mean (l+h)/2, variance (h-l)^2/12; 5 standard errors of the mean.
    const double mean = sum[i] / n, var = sq[i] / n - mean * mean, width = high[i] - low[i];
    EXPECT_NEAR(mean, (low[i] + high[i]) / 2, 5 * width / std::sqrt(12.0 * n));
    EXPECT_NEAR(var, width * width / 12, 0.02 * width * width / 12);
  }
}

TEST(UniformAction, DiscreteSamplesEveryActionAboutEquallyOften) {
  const Space d = Space::discrete(3);
  Rng rng(11);
  Vec a;
  int count[3] = {0, 0, 0};
  const int n = 30000;
  for (int k = 0; k < n; ++k) {
    sample_uniform_action(d, rng, a);
    ASSERT_EQ(a.size(), 1);
    const int i = static_cast<int>(a[0]);
    ASSERT_EQ(a[0], i);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 3);
    ++count[i];
  }
  // Binomial(n, 1/3): standard deviation sqrt(n * 2/9) ~ 82; 5 of them.
  for (int c : count) EXPECT_NEAR(c, n / 3.0, 5 * std::sqrt(n * 2.0 / 9.0));
}

TEST(UniformAction, AnInfiniteBoundIsAnErrorThatNamesIt) {
  Vec low(2), high(2);
  low << -1.0, -1.0;
  high << 1.0, std::numeric_limits<double>::infinity();
  Rng rng(1);
  Vec a;
  try {
    sample_uniform_action(Space::box(low, high), rng, a);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("action bound 1 is not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlrepro
