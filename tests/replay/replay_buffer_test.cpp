#include "replay/replay_buffer.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/archive.hpp"
#include "core/error.hpp"

namespace rlrepro::replay {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(v.size());
  int i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// Transition t has obs (t, -t), action (t/10), reward t, next_obs (t+1, -t-1), terminated t%3==0.
void add_numbered(ReplayBuffer& buf, int t) {
  buf.add(vec({double(t), double(-t)}), vec({t / 10.0}), double(t), vec({t + 1.0, -t - 1.0}), t % 3 == 0);
}

TEST(ReplayBuffer, StoresFloat32AndOverwritesTheOldestWhenFull) {
  ReplayBuffer buf(2, 1, 4);
  for (int t = 0; t < 6; ++t) add_numbered(buf, t);
  EXPECT_EQ(buf.size(), 4u);
  EXPECT_EQ(buf.next_slot(), 2u);
  // Slots 0 and 1 now hold transitions 4 and 5; 2 and 3 still hold 2 and 3.
  const int expected_t[4] = {4, 5, 2, 3};
  for (size_t s = 0; s < 4; ++s) {
    const int t = expected_t[s];
    EXPECT_EQ(buf.obs(s)[0], float(t));
    EXPECT_EQ(buf.obs(s)[1], float(-t));
    EXPECT_EQ(buf.action(s)[0], static_cast<float>(t / 10.0));  // rounded once to float32
    EXPECT_EQ(buf.reward(s), float(t));
    EXPECT_EQ(buf.next_obs(s)[0], float(t + 1));
    EXPECT_EQ(buf.terminated(s), t % 3 == 0);
  }
}

TEST(ReplayBuffer, SampleCopiesTheDrawnSlotsIntoColumns) {
  ReplayBuffer buf(2, 1, 10);
  for (int t = 0; t < 7; ++t) add_numbered(buf, t);
  ReplayBatch batch(2, 1, 5);
  Rng rng(3);
  Rng replica(3);
  buf.sample(4, rng, batch);
  EXPECT_EQ(batch.batch, 4);
  for (int b = 0; b < 4; ++b) {
    // The draw is rng.uniform_int(size), as documented; the replica repeats it independently.
    const size_t slot = replica.uniform_int(7);
    ASSERT_EQ(batch.indices[b], slot);
    const int t = int(slot);
    EXPECT_EQ(batch.obs(0, b), float(t));
    EXPECT_EQ(batch.obs(1, b), float(-t));
    EXPECT_EQ(batch.action(0, b), static_cast<float>(t / 10.0));
    EXPECT_EQ(batch.reward(b), float(t));
    EXPECT_EQ(batch.next_obs(1, b), float(-t - 1));
    EXPECT_EQ(batch.terminated(b), t % 3 == 0 ? 1.0f : 0.0f);
    EXPECT_EQ(batch.weight(b), 1.0f);
  }
}

TEST(ReplayBuffer, SamplingIsUniformOverFilledSlots) {
  ReplayBuffer buf(2, 1, 100);
  for (int t = 0; t < 8; ++t) add_numbered(buf, t);  // only 8 of 100 slots filled
  ReplayBatch batch(2, 1, 64);
  Rng rng(11);
  std::vector<int> counts(8, 0);
  const int rounds = 500;
  for (int r = 0; r < rounds; ++r) {
    buf.sample(64, rng, batch);
    for (int b = 0; b < 64; ++b) {
      ASSERT_LT(batch.indices[b], 8u);
      ++counts[batch.indices[b]];
    }
  }
  // Each count is Binomial(n = 32000, p = 1/8): mean 4000, sd sqrt(n p (1-p)) = 59.2; 5 sd bound.
  for (int c : counts) EXPECT_NEAR(c, 4000, 5 * 59.2);
}

TEST(ReplayBuffer, SaveLoadRestoresEverySlotAndThePosition) {
  ReplayBuffer a(2, 1, 5);
  for (int t = 0; t < 7; ++t) add_numbered(a, t);
  ArchiveWriter w;
  a.save(w, "agent.replay");
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "test");
  ReplayBuffer b(2, 1, 5);
  b.load(r, "agent.replay");
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(b.next_slot(), a.next_slot());
  for (size_t s = 0; s < a.size(); ++s) {
    EXPECT_EQ(b.obs(s), a.obs(s));
    EXPECT_EQ(b.next_obs(s), a.next_obs(s));
    EXPECT_EQ(b.action(s), a.action(s));
    EXPECT_EQ(b.reward(s), a.reward(s));
    EXPECT_EQ(b.terminated(s), a.terminated(s));
  }
  // The same generator state then samples the same batch from both.
  ReplayBatch ba(2, 1, 4), bb(2, 1, 4);
  Rng ra(5), rb(5);
  a.sample(4, ra, ba);
  b.sample(4, rb, bb);
  EXPECT_EQ(ba.obs, bb.obs);
  EXPECT_EQ(ba.reward, bb.reward);
}

TEST(ReplayBuffer, LoadRejectsAnotherShapeNamingTheEntry) {
  ReplayBuffer a(2, 1, 5);
  add_numbered(a, 1);
  ArchiveWriter w;
  a.save(w, "agent.replay");
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "ck.bin");
  ReplayBuffer other_capacity(2, 1, 6);
  try {
    other_capacity.load(r, "agent.replay");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("agent.replay.capacity"), std::string::npos) << e.what();
  }
  ReplayBuffer other_obs(3, 1, 5);
  EXPECT_THROW(other_obs.load(r, "agent.replay"), Error);
}

TEST(ReplayBuffer, BadInputsAreErrors) {
  EXPECT_THROW(ReplayBuffer(0, 1, 5), Error);
  EXPECT_THROW(ReplayBuffer(2, 1, 0), Error);
  ReplayBuffer buf(2, 1, 5);
  EXPECT_THROW(buf.add(vec({1, 2, 3}), vec({0}), 0, vec({1, 2}), false), Error);
  ReplayBatch batch(2, 1, 4);
  Rng rng(1);
  EXPECT_THROW(buf.sample(2, rng, batch), Error);  // empty
  add_numbered(buf, 0);
  EXPECT_THROW(buf.sample(5, rng, batch), Error);  // larger than the batch matrices
}

TEST(ReplayBuffer, LargeCapacityIsAllocatedLazily) {
  // 1e6 slots of 17/6 dims reserve 168 MB of address space; only touched pages cost memory.
  ReplayBuffer buf(17, 6, 1000000);
  Eigen::VectorXd o = Eigen::VectorXd::Ones(17), a = Eigen::VectorXd::Zero(6);
  for (int t = 0; t < 1000; ++t) buf.add(o, a, 1.0, o, false);
  EXPECT_EQ(buf.size(), 1000u);
  EXPECT_EQ(buf.capacity(), 1000000u);
}

}  // namespace
}  // namespace rlrepro::replay
