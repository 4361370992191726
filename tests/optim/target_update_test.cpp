#include "optim/target_update.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "core/error.hpp"
#include "optim/optimizer.hpp"

namespace rlrepro::optim {
namespace {

TEST(TargetUpdate, SoftUpdateIsPolyakAverage) {
  Vector<double> target(3), source(3);
  target << 1.0, -2.0, 10.0;
  source << 3.0, 2.0, 0.0;
  soft_update(target, source, 0.005);  // tau of DDPG/TD3/SAC
  EXPECT_DOUBLE_EQ(target[0], 0.995 * 1.0 + 0.005 * 3.0);
  EXPECT_DOUBLE_EQ(target[1], 0.995 * -2.0 + 0.005 * 2.0);
  EXPECT_DOUBLE_EQ(target[2], 0.995 * 10.0);
}

TEST(TargetUpdate, RepeatedSoftUpdatesConvergeGeometrically) {
  // With a fixed source, target_k - source = (1 - tau)^k (target_0 - source).
  Vector<double> target = Vector<double>::Zero(2), source = Vector<double>::Ones(2);
  for (int k = 0; k < 100; ++k) soft_update(target, source, 0.1);
  EXPECT_NEAR(target[0], 1.0 - std::pow(0.9, 100), 1e-14);
}

TEST(TargetUpdate, TauOneCopiesTauZeroKeeps) {
  Vector<float> target(2), source(2);
  target << 1, 2;
  source << 5, 7;
  soft_update(target, source, 0.0);
  EXPECT_EQ(target, (Vector<float>(2) << 1, 2).finished());
  soft_update(target, source, 1.0);
  EXPECT_EQ(target, source);
}

TEST(TargetUpdate, HardUpdateCopiesIntoExistingStorage) {
  Vector<float> target = Vector<float>::Zero(3), source(3);
  source << 1, 2, 3;
  const float* storage = target.data();
  hard_update(target, source);
  EXPECT_EQ(target, source);
  EXPECT_EQ(target.data(), storage);
}

TEST(TargetUpdate, WorksOnMapsIntoFlatBuffers) {
  // Only the mapped window [1, 1 + 9) of the target changes.
  std::vector<double> target_buf(20, 0.0), source_buf(20, 4.0);
  soft_update(Eigen::Map<Vector<double>>(target_buf.data() + 1, 9), Eigen::Map<const Vector<double>>(source_buf.data(), 9), 0.25);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(target_buf[i], (i >= 1 && i < 10) ? 1.0 : 0.0) << i;
}

TEST(TargetUpdate, SizeMismatchAndBadTauAreErrors) {
  Vector<double> a(2), b(3);
  try {
    soft_update(a, b, 0.5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "soft_update: target has 2 parameters, source has 3");
  }
  EXPECT_THROW(hard_update(a, b), Error);
  Vector<double> c(2);
  EXPECT_THROW(soft_update(a, c, 1.5), Error);
  EXPECT_THROW(soft_update(a, c, -0.1), Error);
}

}  // namespace
}  // namespace rlrepro::optim
