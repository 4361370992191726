#include "replay/replay_memory.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "replay/prioritized_buffer.hpp"

namespace rlrepro::replay {
namespace {

void add_numbered(ReplayMemory& m, ReplayBuffer& direct, int t) {
  Eigen::VectorXd o(1), a(1), n(1);
  o << t;
  a << 0.25;
  n << t + 1;
  m.add(o, a, double(t), n, t % 3 == 0);
  direct.add(o, a, double(t), n, t % 3 == 0);
}

// The interface is a pass-through: the uniform memory samples exactly what a ReplayBuffer fed the same
// transitions samples with the same stream (weights 1), whatever env_step says.
TEST(ReplayMemory, UniformSamplesAsItsBufferAndIgnoresTdErrors) {
  auto m = make_uniform_memory(1, 1, 16);
  ReplayBuffer direct(1, 1, 16);
  for (int t = 0; t < 10; ++t) add_numbered(*m, direct, t);
  EXPECT_EQ(m->size(), 10u);
  ReplayBatch a(1, 1, 6), b(1, 1, 6);
  Rng ra(7), rb(7);
  m->sample(6, 123456, ra, a);
  direct.sample(6, rb, b);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.terminated, b.terminated);
  EXPECT_EQ(a.weight, FloatRow::Ones(6));
  // No TD errors (a core that computes none) and TD errors of any size are both accepted, and the
  // draws stay uniform: the same stream gives the same batch after them.
  m->update_priorities(std::span<const size_t>(a.indices.data(), 6), {});
  const std::vector<double> td = {100.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  m->update_priorities(std::span<const size_t>(a.indices.data(), 6), td);
  Rng rc(7);
  ReplayBatch c(1, 1, 6);
  m->sample(6, 0, rc, c);
  EXPECT_EQ(c.obs, b.obs);
  EXPECT_EQ(c.weight, FloatRow::Ones(6));
}

TEST(ReplayMemory, PrioritizedSamplesAsItsBufferAndNeedsOneTdErrorPerSlot) {
  PerConfig config;
  auto m = make_prioritized_memory(1, 1, 16, config);
  PrioritizedReplayBuffer direct(1, 1, 16, config);
  for (int t = 0; t < 10; ++t) {
    Eigen::VectorXd o(1), a(1), n(1);
    o << t;
    a << 0.25;
    n << t + 1;
    m->add(o, a, double(t), n, false);
    direct.add(o, a, double(t), n, false);
  }
  ReplayBatch a(1, 1, 4), b(1, 1, 4);
  Rng ra(3), rb(3);
  m->sample(4, 500, ra, a);
  direct.sample(4, 500, rb, b);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.weight, b.weight);
  const std::vector<double> td = {5.0, 0.1, 2.0, 0.3};
  m->update_priorities(std::span<const size_t>(a.indices.data(), 4), td);
  direct.update_priorities(std::span<const size_t>(b.indices.data(), 4), td);
  Rng rc(11), rd(11);
  m->sample(4, 501, rc, a);
  direct.sample(4, 501, rd, b);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.weight, b.weight);
  // A core that gives no TD errors cannot drive prioritized replay: refused, not silently skipped.
  EXPECT_THROW(m->update_priorities(std::span<const size_t>(a.indices.data(), 4), {}), Error);
}

}  // namespace
}  // namespace rlrepro::replay
