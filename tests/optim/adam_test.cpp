#include "optim/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro::optim {
namespace {

// Adam written plainly from Kingma & Ba's Algorithm 1 with PyTorch's placement of eps (outside the
// sqrt of the bias-corrected v) and L2 weight decay added to the gradient; independent of adam.cpp's
// torch-ordered arithmetic.
struct ReferenceAdam {
  double lr, b1, b2, eps, wd;
  std::vector<double> m, v;
  int t = 0;
  void step(std::vector<double>& p, const std::vector<double>& grad) {
    ++t;
    for (size_t i = 0; i < p.size(); ++i) {
      const double g = grad[i] + wd * p[i];
      m[i] = b1 * m[i] + (1 - b1) * g;
      v[i] = b2 * v[i] + (1 - b2) * g * g;
      const double m_hat = m[i] / (1 - std::pow(b1, t));
      const double v_hat = v[i] / (1 - std::pow(b2, t));
      p[i] -= lr * m_hat / (std::sqrt(v_hat) + eps);
    }
  }
};

std::vector<std::vector<double>> gradient_sequence(int steps, int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<double>> gs(steps, std::vector<double>(n));
  for (auto& g : gs)
    for (auto& x : g) x = rng.normal(0.0, 2.0);
  return gs;
}

void expect_matches_reference(const AdamConfig& c, int steps) {
  const int n = 7;
  const auto grads = gradient_sequence(steps, n, 11);
  std::vector<double> p_ref = {0.5, -1.0, 2.0, 0.0, 3.0, -0.25, 1e-3};
  ReferenceAdam ref{c.lr, c.beta1, c.beta2, c.eps, c.weight_decay, std::vector<double>(n), std::vector<double>(n)};
  Adam<double> adam(n, c);
  Vector<double> p = Eigen::Map<Vector<double>>(p_ref.data(), n);
  for (int s = 0; s < steps; ++s) {
    ref.step(p_ref, grads[s]);
    adam.step(p, Eigen::Map<const Vector<double>>(grads[s].data(), n));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(p[i], p_ref[i], 1e-13 * (1 + std::abs(p_ref[i]))) << "step " << s << " i " << i;
  }
  EXPECT_EQ(adam.steps_taken(), steps);
}

TEST(Adam, MatchesReferenceLoopWithDefaults) { expect_matches_reference(AdamConfig{}, 20); }

TEST(Adam, MatchesReferenceLoopWithLargeLrAndOtherBetas) {
  expect_matches_reference(AdamConfig{.lr = 0.3, .beta1 = 0.5, .beta2 = 0.9, .eps = 1e-3, .weight_decay = 0}, 15);
}

TEST(Adam, MatchesReferenceLoopWithWeightDecay) {
  // 1e-2 is the original DDPG critic's L2 coefficient.
  expect_matches_reference(AdamConfig{.lr = 1e-2, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8, .weight_decay = 1e-2}, 20);
}

TEST(Adam, FirstStepMovesEachParameterByLrTimesSignOfGradient) {
  // At t = 1, m_hat = g and v_hat = g^2, so the step is lr * g / (|g| + eps): lr*sign(g) to within
  // eps/|g|, and exactly 0 for g = 0.
  const double lr = 1e-3, eps = 1e-8;
  Adam<double> adam(5, AdamConfig{.lr = lr});
  Vector<double> p(5), g(5);
  p << 1, 2, 3, 4, 5;
  g << 0.5, -3.0, 1e-4, 0.0, -1e6;
  const Vector<double> p0 = p;
  adam.step(p, g);
  for (int i = 0; i < 5; ++i) {
    const double expected = -lr * g[i] / (std::abs(g[i]) + eps);
    EXPECT_NEAR(p[i] - p0[i], expected, 1e-15) << i;
  }
  EXPECT_EQ(p[3], p0[3]);
  EXPECT_NEAR(p[0] - p0[0], -lr, lr * 1e-7);
  EXPECT_NEAR(p[1] - p0[1], +lr, lr * 1e-7);
}

TEST(Adam, TwoStepsByHand) {
  // lr 0.1, betas (0.9, 0.999), eps 0, g1 = +1, g2 = -1, p0 = 0:
  //  t=1: m = 0.1, v = 0.001, m_hat = 1, v_hat = 1                       -> p = -0.1
  //  t=2: m = 0.09 - 0.1 = -0.01, v = 0.000999 + 0.001 = 0.001999,
  //       m_hat = -0.01 / 0.19 = -1/19, v_hat = 0.001999 / 0.001999 = 1 -> p = -0.1 + 0.1/19
  Adam<double> adam(1, AdamConfig{.lr = 0.1, .eps = 0.0});
  Vector<double> p = Vector<double>::Zero(1), g(1);
  g << 1.0;
  adam.step(p, g);
  EXPECT_NEAR(p[0], -0.1, 1e-15);
  g << -1.0;
  adam.step(p, g);
  EXPECT_NEAR(p[0], -0.1 + 0.1 / 19.0, 1e-15);
  EXPECT_NEAR(adam.exp_avg()[0], -0.01, 1e-16);
  EXPECT_NEAR(adam.exp_avg_sq()[0], 0.001999, 1e-17);
}

TEST(Adam, FloatAgreesWithDoubleReferenceToFloatPrecision) {
  const int n = 7, steps = 20;
  const auto grads = gradient_sequence(steps, n, 5);
  std::vector<double> p_ref(n, 0.5);
  ReferenceAdam ref{1e-2, 0.9, 0.999, 1e-8, 0.0, std::vector<double>(n), std::vector<double>(n)};
  Adam<float> adam(n, AdamConfig{.lr = 1e-2});
  Vector<float> p = Vector<float>::Constant(n, 0.5f);
  for (int s = 0; s < steps; ++s) {
    ref.step(p_ref, grads[s]);
    adam.step(p, Eigen::Map<const Vector<double>>(grads[s].data(), n).cast<float>().eval());
  }
  // Each step moves a parameter by at most about lr = 1e-2; float rounding of that is ~1e-9 per step.
  for (int i = 0; i < n; ++i) EXPECT_NEAR(p[i], p_ref[i], 1e-6) << i;
}

// The float step runs as one pass (adam.cpp); the three Eigen expressions it replaces are the
// reference. Parameter vectors starting at every float offset from a 32-byte boundary (so every
// scalar head length of Eigen's assignment to p), lengths that leave every tail, both lerp forms,
// weight decay, and gradients spread over many magnitudes with exact zeros; p, m and v compared bit
// for bit after every step.
TEST(Adam, FloatOnePassStepHasTheBitsOfTheThreeEigenPasses) {
  const AdamConfig configs[] = {AdamConfig{},
                                AdamConfig{.lr = 3e-4, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8, .weight_decay = 1e-2},
                                AdamConfig{.lr = 0.05, .beta1 = 0.3, .beta2 = 0.9, .eps = 1e-3, .weight_decay = 0}};
  Rng rng(17);
  long compared = 0;
  for (const AdamConfig& c : configs)
    for (int offset = 0; offset < 8; ++offset)
      for (int n : {1, 7, 8, 9, 23, 64, 100, 1031}) {
        Eigen::Matrix<float, Eigen::Dynamic, 1> store_a(n + 16), store_b(n + 16);
        for (Eigen::Index i = 0; i < store_a.size(); ++i) store_a[i] = store_b[i] = float(rng.normal(0.0, 1.0));
        const auto start = [&](Eigen::Matrix<float, Eigen::Dynamic, 1>& s) {
          const auto misalign = (reinterpret_cast<uintptr_t>(s.data()) / sizeof(float)) % 8;
          return Eigen::Index((8 - misalign + offset) % 8);
        };
        auto pa = store_a.segment(start(store_a), n);
        auto pb = store_b.segment(start(store_b), n);
        ASSERT_EQ((reinterpret_cast<uintptr_t>(pa.data()) / sizeof(float)) % 8, size_t(offset));
        Adam<float> one(n, c), three(n, c);
        Vector<float> g(n);
        for (int step = 0; step < 30; ++step) {
          for (Eigen::Index i = 0; i < n; ++i) {
            const unsigned r = rng.uniform_int(10);
            g[i] = r == 0 ? 0.f : float(rng.normal(0.0, 1.0) * std::pow(10.0, rng.uniform(-8, 2)));
          }
          detail::g_adam_three_passes = false;
          one.step(pa, g);
          detail::g_adam_three_passes = true;
          three.step(pb, g);
          detail::g_adam_three_passes = false;
          ASSERT_EQ(std::memcmp(pa.data(), pb.data(), sizeof(float) * n), 0) << "offset " << offset << " n " << n << " step " << step;
          ASSERT_EQ(std::memcmp(one.exp_avg().data(), three.exp_avg().data(), sizeof(float) * n), 0);
          ASSERT_EQ(std::memcmp(one.exp_avg_sq().data(), three.exp_avg_sq().data(), sizeof(float) * n), 0) << "offset " << offset << " n " << n << " step " << step << " config " << (&c - configs);
          compared += n;
        }
      }
  EXPECT_GT(compared, 500000);
}

TEST(Adam, RejectsBadHyperparametersAndSizes) {
  EXPECT_THROW(Adam<float>(3, AdamConfig{.lr = -1}), Error);
  EXPECT_THROW(Adam<float>(3, AdamConfig{.beta1 = 1.0}), Error);
  EXPECT_THROW(Adam<float>(3, AdamConfig{.beta2 = -0.1}), Error);
  EXPECT_THROW(Adam<float>(3, AdamConfig{.eps = -1e-8}), Error);
  EXPECT_THROW(Adam<float>(3, AdamConfig{.weight_decay = -1}), Error);
  try {
    Adam<float>(3, AdamConfig{.beta1 = 1.5});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Adam: beta1 must be in [0, 1), got 1.5");
  }
  Adam<float> adam(3);
  Vector<float> p(3), g(4);
  try {
    adam.step(p, g);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Adam::step: optimiser has 3 parameters, got params of size 3 and grads of size 4");
  }
  EXPECT_EQ(adam.steps_taken(), 0);
}

TEST(Adam, LearningRateCanBeChanged) {
  Adam<double> adam(1, AdamConfig{.lr = 1.0});
  adam.set_learning_rate(0.25);
  Vector<double> p = Vector<double>::Zero(1), g = Vector<double>::Constant(1, 2.0);
  adam.step(p, g);
  EXPECT_NEAR(p[0], -0.25, 1e-8);
  EXPECT_THROW(adam.set_learning_rate(-1), Error);
}

}  // namespace
}  // namespace rlrepro::optim
