// Once warmed up, SAC's update, act and observe make no heap allocation: every malloc of the
// process is counted (heap_counter.cpp interposes glibc's allocator) around 10 updates.
#include <gtest/gtest.h>

#include "algos/sac/sac_agent.hpp"
#include "tests/support/heap_counter.hpp"

namespace rlrepro::algos {
namespace {

void expect_no_allocation(SacSettings s) {
  const Space obs = Space::box(std::vector<int>{17}, -10.0, 10.0);
  const Space act = Space::box(std::vector<int>{6}, -1.0, 1.0);
  s.start_steps = 0;
  s.update_after = 0;
  s.buffer_size = 5000;
  auto agent = make_sac_agent(s, obs, act, 3);
  Diagnostics diag(agent->diagnostic_names());
  Rng rng(1);
  Vec o = Vec::Zero(17), n(17), a(6);
  auto add = [&] {
    for (int i = 0; i < 17; ++i) n[i] = rng.normal();
    for (int i = 0; i < 6; ++i) a[i] = rng.uniform(-1, 1);
    agent->observe({o, a, rng.normal(), n, rng.bernoulli(0.05), false});
    o = n;
  };
  for (int t = 0; t < 600; ++t) add();
  int64_t step = 600;
  for (int k = 0; k < 3; ++k) agent->update(++step, diag);  // warm-up
  Vec action(6);
  int64_t allocations = 0;
  {
    testing::HeapCounter counter;
    for (int k = 0; k < 10; ++k) {
      add();
      agent->act(o, action, true);
      agent->act(o, action, false);
      agent->update(++step, diag);
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0);
  // Control: the counter does see an allocation made while it is alive.
  testing::HeapCounter control;
  Eigen::VectorXd v = Eigen::VectorXd::Constant(1000, 1.0);
  volatile double keep = v.sum();
  (void)keep;
  EXPECT_GT(control.allocations(), 0);
}

TEST(SacNoAlloc, V2AutoAlphaUpdateAllocatesNothing) {
  SacSettings s;
  s.hidden = {64, 64};
  s.batch_size = 64;
  expect_no_allocation(s);
}

TEST(SacNoAlloc, PaperSizedUpdateAllocatesNothing) {
  SacSettings s;  // 256-256, batch 256: GEMM blocks at their largest
  expect_no_allocation(s);
}

TEST(SacNoAlloc, V1UpdateAllocatesNothing) {
  SacSettings s;
  s.variant = SacVariant::V1;
  s.hidden = {64, 64};
  s.batch_size = 64;
  expect_no_allocation(s);
}

TEST(SacNoAlloc, PrioritizedReplayUpdateAllocatesNothing) {
  SacSettings s;
  s.per = true;
  s.hidden = {64, 64};
  s.batch_size = 64;
  expect_no_allocation(s);
}

}  // namespace
}  // namespace rlrepro::algos
