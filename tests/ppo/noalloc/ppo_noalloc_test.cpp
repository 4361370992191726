// Once the agent exists and has run one rollout, a whole further rollout - act, observe and the
// update with all its epochs - performs no heap allocation (counted with the replaced allocator),
// for Box and Discrete actions, with observation and reward normalisation on.
#include <gtest/gtest.h>

#include "algos/ppo/ppo_agent.hpp"
#include "core/rng.hpp"
#include "tests/support/heap_counter.hpp"

namespace rlrepro::algos {
namespace {

using rlrepro::testing::start_counting_allocations;
using rlrepro::testing::stop_counting_allocations;

TEST(PpoNoAlloc, CounterSeesAllocations) {
  start_counting_allocations();
  auto* v = new std::vector<float>(100, 1.0f);
  const long n = stop_counting_allocations();
  EXPECT_GE(n, 2);
  delete v;
}

// Feeds `steps` synthetic transitions (episodes of 50 steps ending by truncation, every 7th a
// termination) through act/observe/update.
void feed(PpoAgent& agent, int steps, Rng& rng, Vec& obs, Vec& next, Vec& action, Diagnostics& diag, int64_t& t) {
  for (int i = 0; i < steps; ++i, ++t) {
    agent.act(obs, action, true);
    for (Eigen::Index j = 0; j < next.size(); ++j) next[j] = rng.normal();
    const bool truncated = t % 50 == 49, terminated = t % 7 == 6;
    agent.observe({obs, action, rng.normal(), next, terminated, truncated});
    agent.update(t + 1, diag);
    obs = next;
  }
}

void expect_no_allocation(const Space& act_space) {
  PpoSettings s;  // the `ppo` defaults: 64-64, minibatch 64, 10 epochs, both normalisers
  s.n_steps = 256;
  const int obs_dim = 11;
  PpoAgent agent(s, Space::box(std::vector<int>{obs_dim}, -INFINITY, INFINITY), act_space, 3);
  Diagnostics diag(agent.diagnostic_names());
  Rng rng(4);
  Vec obs = Vec::Zero(obs_dim), next = Vec::Zero(obs_dim), action;
  int64_t t = 0;
  feed(agent, s.n_steps, rng, obs, next, action, diag, t);  // warm-up: one rollout and one update
  ASSERT_EQ(agent.updates(), 1);
  start_counting_allocations();
  feed(agent, s.n_steps, rng, obs, next, action, diag, t);
  const long n = stop_counting_allocations();
  EXPECT_EQ(agent.updates(), 2);
  EXPECT_EQ(n, 0) << "heap allocations during a rollout and its update";
}

TEST(PpoNoAlloc, BoxRolloutAndUpdate) { expect_no_allocation(Space::box(std::vector<int>{3}, -1.0, 1.0)); }
TEST(PpoNoAlloc, DiscreteRolloutAndUpdate) { expect_no_allocation(Space::discrete(4)); }

}  // namespace
}  // namespace rlrepro::algos
