#include "replay/prioritized_buffer.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/archive.hpp"
#include "core/error.hpp"

namespace rlrepro::replay {
namespace {

void add_numbered(PrioritizedReplayBuffer& buf, int t) {
  Eigen::VectorXd o(1), a(1), n(1);
  o << t;
  a << 0.5;
  n << t + 1;
  buf.add(o, a, double(t), n, false);
}

TEST(PrioritizedReplayBuffer, NewTransitionsEnterAtTheMaximumPrioritySoFar) {
  PerConfig c;  // alpha 0.6, epsilon 1e-6
  PrioritizedReplayBuffer buf(1, 1, 8, c);
  add_numbered(buf, 0);
  EXPECT_EQ(buf.tree().get(0), 1.0);  // before any update: 1 (Schaul et al., Algorithm 1)
  add_numbered(buf, 1);
  const size_t slots[2] = {0, 1};
  const double td[2] = {3.0, 0.5};
  buf.update_priorities(slots, td);
  const double p0 = std::pow(3.0 + 1e-6, 0.6), p1 = std::pow(0.5 + 1e-6, 0.6);
  EXPECT_DOUBLE_EQ(buf.tree().get(0), p0);
  EXPECT_DOUBLE_EQ(buf.tree().get(1), p1);
  EXPECT_DOUBLE_EQ(buf.max_priority(), p0);
  add_numbered(buf, 2);
  EXPECT_DOUBLE_EQ(buf.tree().get(2), p0);
  // A smaller error never lowers the running maximum.
  const size_t s0[1] = {0};
  const double small[1] = {0.1};
  buf.update_priorities(s0, small);
  add_numbered(buf, 3);
  EXPECT_DOUBLE_EQ(buf.tree().get(3), p0);
}

TEST(PrioritizedReplayBuffer, SamplingFrequenciesFollowPriorityToTheAlpha) {
  PerConfig c;
  PrioritizedReplayBuffer buf(1, 1, 4, c);
  for (int t = 0; t < 4; ++t) add_numbered(buf, t);
  const size_t slots[4] = {0, 1, 2, 3};
  const double td[4] = {1.0, 2.0, 4.0, 8.0};
  buf.update_priorities(slots, td);
  double total = 0;
  double p[4];
  for (int i = 0; i < 4; ++i) total += p[i] = std::pow(td[i] + c.epsilon, c.alpha);  // eq. 24 numerators
  ReplayBatch batch(1, 1, 32);
  Rng rng(9);
  std::vector<int> counts(4, 0);
  const int rounds = 1000;
  for (int r = 0; r < rounds; ++r) {
    buf.sample(32, 0, rng, batch);
    for (int b = 0; b < 32; ++b) ++counts[batch.indices[b]];
  }
  // Stratified sampling has at most the binomial variance; 5 binomial sd is a safe bound.
  const double n = 32.0 * rounds;
  for (int i = 0; i < 4; ++i) {
    const double q = p[i] / total;
    EXPECT_NEAR(counts[i], n * q, 5 * std::sqrt(n * q * (1 - q))) << "slot " << i;
  }
}

TEST(PrioritizedReplayBuffer, WeightsAreNormalisedImportanceRatiosAtTheScheduledBeta) {
  PerConfig c;
  PrioritizedReplayBuffer buf(1, 1, 4, c);
  for (int t = 0; t < 4; ++t) add_numbered(buf, t);
  const size_t slots[4] = {0, 1, 2, 3};
  const double td[4] = {1.0, 2.0, 4.0, 8.0};
  buf.update_priorities(slots, td);
  double p[4], total = 0;
  for (int i = 0; i < 4; ++i) total += p[i] = std::pow(td[i] + c.epsilon, c.alpha);
  for (int64_t step : {0, 100, 600, 5000}) {
    const double beta = std::min(1.0, 0.4 + 0.001 * step);  // the paper's schedule, capped at 1
    ReplayBatch batch(1, 1, 16);
    Rng rng(4);
    buf.sample(16, step, rng, batch);
    // eq. 25 with N = 4 and P(i) = p_i / total, divided by the largest weight over the buffer
    // (that of the smallest priority).
    double w_max = 0;
    for (int i = 0; i < 4; ++i) w_max = std::max(w_max, std::pow(4 * p[i] / total, -beta));
    for (int b = 0; b < 16; ++b) {
      const size_t i = batch.indices[b];
      EXPECT_NEAR(batch.weight(b), std::pow(4 * p[i] / total, -beta) / w_max, 1e-6) << "step " << step;
      EXPECT_EQ(batch.obs(0, b), float(i));  // the stored transition of that slot
    }
  }
}

TEST(PrioritizedReplayBuffer, StratifiedSampleDrawsOneSlotPerSegment) {
  PerConfig c;
  c.alpha = 1.0;
  c.epsilon = 1e-12;
  PrioritizedReplayBuffer buf(1, 1, 4, c);
  for (int t = 0; t < 4; ++t) add_numbered(buf, t);
  const size_t slots[4] = {0, 1, 2, 3};
  const double td[4] = {1.0, 1.0, 1.0, 1.0};
  buf.update_priorities(slots, td);
  // Equal priorities and a batch of 4: segment b covers exactly slot b.
  ReplayBatch batch(1, 1, 4);
  Rng rng(2);
  for (int r = 0; r < 20; ++r) {
    buf.sample(4, 0, rng, batch);
    for (int b = 0; b < 4; ++b) EXPECT_EQ(batch.indices[b], size_t(b));
  }
}

TEST(PrioritizedReplayBuffer, SaveLoadRestoresPrioritiesAndTheTreeExactly) {
  PerConfig c;
  PrioritizedReplayBuffer a(1, 1, 6, c);
  for (int t = 0; t < 9; ++t) add_numbered(a, t);
  const size_t slots[3] = {1, 4, 5};
  const double td[3] = {0.3, 7.0, 2.0};
  a.update_priorities(slots, td);
  ArchiveWriter w;
  a.save(w, "agent.replay");
  PrioritizedReplayBuffer b(1, 1, 6, c);
  b.load(ArchiveReader::from_bytes(w.serialize(), "test"), "agent.replay");
  EXPECT_EQ(b.max_priority(), a.max_priority());
  EXPECT_EQ(b.tree().total(), a.tree().total());
  EXPECT_TRUE(b.tree().consistent());
  ReplayBatch ba(1, 1, 5), bb(1, 1, 5);
  Rng ra(8), rb(8);
  a.sample(5, 10, ra, ba);
  b.sample(5, 10, rb, bb);
  EXPECT_EQ(ba.indices, bb.indices);
  EXPECT_EQ(ba.weight, bb.weight);
  EXPECT_EQ(ba.obs, bb.obs);
}

TEST(PrioritizedReplayBuffer, RejectsNonFiniteErrorsAndUnfilledSlots) {
  PrioritizedReplayBuffer buf(1, 1, 4);
  add_numbered(buf, 0);
  const size_t s0[1] = {0}, s3[1] = {3};
  const double nan[1] = {std::nan("")}, one[1] = {1.0};
  EXPECT_THROW(buf.update_priorities(s0, nan), Error);
  EXPECT_THROW(buf.update_priorities(s3, one), Error);
}

}  // namespace
}  // namespace rlrepro::replay
