#include "optim/rmsprop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro::optim {
namespace {

// RMSprop written plainly from the update rules in torch.optim.RMSprop's documentation (square
// average, optional centring by the gradient average, eps added after the sqrt, optional momentum
// buffer), independent of rmsprop.cpp's torch-ordered arithmetic.
struct ReferenceRmsprop {
  RmspropConfig c;
  std::vector<double> v, a, b;
  void step(std::vector<double>& p, const std::vector<double>& grad) {
    for (size_t i = 0; i < p.size(); ++i) {
      const double g = grad[i] + c.weight_decay * p[i];
      v[i] = c.alpha * v[i] + (1 - c.alpha) * g * g;
      double denom;
      if (c.centered) {
        a[i] = c.alpha * a[i] + (1 - c.alpha) * g;
        denom = std::sqrt(v[i] - a[i] * a[i]) + c.eps;
      } else {
        denom = std::sqrt(v[i]) + c.eps;
      }
      if (c.momentum > 0) {
        b[i] = c.momentum * b[i] + g / denom;
        p[i] -= c.lr * b[i];
      } else {
        p[i] -= c.lr * g / denom;
      }
    }
  }
};

void expect_matches_reference(const RmspropConfig& c, int steps) {
  const int n = 6;
  Rng rng(21);
  std::vector<double> p_ref = {0.5, -1.0, 2.0, 0.0, 3.0, -0.25};
  ReferenceRmsprop ref{c, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  Rmsprop<double> opt(n, c);
  Vector<double> p = Eigen::Map<Vector<double>>(p_ref.data(), n);
  std::vector<double> g(n);
  for (int s = 0; s < steps; ++s) {
    for (auto& x : g) x = rng.normal(0.3, 1.5);
    ref.step(p_ref, g);
    opt.step(p, Eigen::Map<const Vector<double>>(g.data(), n));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(p[i], p_ref[i], 1e-12 * (1 + std::abs(p_ref[i]))) << "step " << s << " i " << i;
  }
  EXPECT_EQ(opt.steps_taken(), steps);
}

TEST(Rmsprop, MatchesReferencePlain) { expect_matches_reference(RmspropConfig{}, 20); }

TEST(Rmsprop, MatchesReferenceCentered) {
  expect_matches_reference(RmspropConfig{.lr = 1e-2, .alpha = 0.9, .eps = 1e-6, .centered = true}, 20);
}

TEST(Rmsprop, MatchesReferenceMomentum) {
  expect_matches_reference(RmspropConfig{.lr = 1e-3, .alpha = 0.95, .eps = 1e-4, .momentum = 0.9}, 20);
}

TEST(Rmsprop, MatchesReferenceWeightDecay) {
  expect_matches_reference(RmspropConfig{.lr = 1e-2, .alpha = 0.99, .eps = 1e-8, .weight_decay = 0.1}, 20);
}

TEST(Rmsprop, MatchesReferenceMinAtarSettings) { expect_matches_reference(minatar_dqn_rmsprop(), 30); }

TEST(Rmsprop, FirstStepByHand) {
  // t = 1, plain: v = (1 - alpha) g^2, so p moves by -lr g / (sqrt(1 - alpha) |g| + eps).
  // alpha 0.99, g = 2: sqrt(v) = 0.2, step = -lr * 2 / (0.2 + eps) ~ -10 lr.
  const double lr = 1e-2, eps = 1e-8;
  Rmsprop<double> opt(1, RmspropConfig{.lr = lr});
  Vector<double> p = Vector<double>::Zero(1), g = Vector<double>::Constant(1, 2.0);
  opt.step(p, g);
  EXPECT_NEAR(p[0], -lr * 2.0 / (std::sqrt(0.01 * 4.0) + eps), 1e-15);
  EXPECT_NEAR(opt.square_avg()[0], 0.04, 1e-16);
}

TEST(Rmsprop, CenteredFirstStepByHand) {
  // t = 1, centered: v = (1-a) g^2, grad_avg = (1-a) g, v - grad_avg^2 = a (1-a) g^2.
  // alpha 0.95, eps 0.01, g = -1: denom = sqrt(0.95 * 0.05) + 0.01, p moves by +lr / denom.
  const double lr = 2.5e-4;
  Rmsprop<double> opt(1, RmspropConfig{.lr = lr, .alpha = 0.95, .eps = 0.01, .centered = true});
  Vector<double> p = Vector<double>::Zero(1), g = Vector<double>::Constant(1, -1.0);
  opt.step(p, g);
  EXPECT_NEAR(p[0], lr / (std::sqrt(0.95 * 0.05) + 0.01), 1e-15);
  EXPECT_NEAR(opt.grad_avg()[0], -0.05, 1e-16);
}

TEST(Rmsprop, MinAtarConfigIsWhatMinAtarDqnPassesToTorch) {
  // kenjyoung/MinAtar examples/dqn.py: STEP_SIZE 0.00025, SQUARED_GRAD_MOMENTUM 0.95,
  // MIN_SQUARED_GRAD 0.01, GRAD_MOMENTUM 0.95, centered=True.
  const RmspropConfig c = minatar_dqn_rmsprop();
  EXPECT_EQ(c.lr, 0.00025);
  EXPECT_EQ(c.alpha, 0.95);
  EXPECT_EQ(c.eps, 0.01);
  EXPECT_EQ(c.momentum, 0.95);
  EXPECT_TRUE(c.centered);
  EXPECT_EQ(c.weight_decay, 0.0);
  EXPECT_EQ(minatar_dqn_rmsprop(false).momentum, 0.0);
}

TEST(Rmsprop, CenteredNegativeVarianceIsClampedToZeroNotNaN) {
  // v - grad_avg^2 >= 0 in exact arithmetic, but rounding can push it below 0 when the gradient is
  // almost constant; torch then takes sqrt of a negative number and the parameter becomes NaN.
  // Such a state is built directly here (v = 1, grad_avg = g = 1 + 2^-10): after the step
  // v = 0.95 + 0.05 g^2 < g^2 = grad_avg^2, so the clamped denominator is 0 + eps and
  // p moves by exactly -lr g / eps.
  const float g0 = 1.0f + 0x1p-10f;
  const RmspropConfig c{.lr = 1e-3, .alpha = 0.95, .eps = 0.01, .centered = true};
  ArchiveWriter w;
  Rmsprop<float>(1, c).save(w, "opt");
  // Rebuild the archive with the crafted moments.
  const ArchiveReader fresh = ArchiveReader::from_bytes(w.serialize(), "fresh");
  ArchiveWriter crafted;
  for (const std::string& key : fresh.keys()) {
    const float one = 1.0f;
    if (key == "opt.square_avg") crafted.put_array<float>(key, &one, {1});
    else if (key == "opt.grad_avg") crafted.put_array<float>(key, &g0, {1});
    else if (fresh.kind(key) == ArchiveKind::Array) crafted.put_array<float>(key, fresh.get_vector<float>(key).data(), {1});
    else if (fresh.kind(key) == ArchiveKind::F64) crafted.put_f64(key, fresh.get_f64(key));
    else if (fresh.kind(key) == ArchiveKind::U64) crafted.put_u64(key, fresh.get_u64(key));
    else crafted.put_string(key, fresh.get_string(key));
  }
  Rmsprop<float> opt(1, c);
  opt.load(ArchiveReader::from_bytes(crafted.serialize(), "crafted"), "opt");
  Vector<float> p = Vector<float>::Zero(1), g = Vector<float>::Constant(1, g0);
  opt.step(p, g);
  ASSERT_TRUE(std::isfinite(p[0]));
  EXPECT_NEAR(p[0], -1e-3 * g0 / 0.01, 1e-6);
}

TEST(Rmsprop, FloatAgreesWithDoubleReference) {
  const int n = 4;
  const RmspropConfig c = minatar_dqn_rmsprop();
  ReferenceRmsprop ref{c, std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  std::vector<double> p_ref(n, 0.1);
  Rmsprop<float> opt(n, c);
  Vector<float> p = Vector<float>::Constant(n, 0.1f);
  Rng rng(3);
  std::vector<double> g(n);
  for (int s = 0; s < 20; ++s) {
    // Multiples of 1/8 are exact in float, so both see the same gradients.
    for (auto& x : g) x = std::round(rng.normal(0, 2) * 8) / 8;
    ref.step(p_ref, g);
    opt.step(p, Eigen::Map<const Vector<double>>(g.data(), n).cast<float>().eval());
  }
  for (int i = 0; i < n; ++i) EXPECT_NEAR(p[i], p_ref[i], 1e-6) << i;
}

TEST(Rmsprop, RejectsBadHyperparametersAndSizes) {
  EXPECT_THROW(Rmsprop<float>(2, RmspropConfig{.lr = -1}), Error);
  EXPECT_THROW(Rmsprop<float>(2, RmspropConfig{.alpha = 1.5}), Error);
  EXPECT_THROW(Rmsprop<float>(2, RmspropConfig{.eps = -1}), Error);
  EXPECT_THROW(Rmsprop<float>(2, RmspropConfig{.momentum = -0.1}), Error);
  Rmsprop<float> opt(2);
  Vector<float> p(3), g(2);
  try {
    opt.step(p, g);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "RMSprop::step: optimiser has 2 parameters, got params of size 3 and grads of size 2");
  }
}

}  // namespace
}  // namespace rlrepro::optim
