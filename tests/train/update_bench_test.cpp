// `rlrepro bench update` (algos/common/update_bench.hpp) on the four papers' off-policy learners:
// the FLOPs that each agent's UpdateCost lists (the cost model's count, written by hand from the
// networks) equal the FLOPs that nn::gemm itself counts during real updates (nn/gemm_tally.hpp),
// so every figure "of peak" that the benchmark prints rests on the products the update performs.
#include <gtest/gtest.h>

#include "train/registered_update_bench.hpp"

namespace rlrepro {
namespace {

TEST(UpdateBench, EachLearnersListedGemmsAreTheProductsItsUpdatePerforms) {
  for (const PaperLearner& l : paper_off_policy_learners()) {  // those of `bench update --papers`
    SCOPED_TRACE(l.algo);
    algos::UpdateBenchOptions opt;
    opt.fill = 600;  // more than any of these learners' batch (256 at most)
    opt.warmup_updates = 2;
    opt.seconds = 0.05;
    if (l.minatar) use_minatar_problem(opt);
    const algos::UpdateBenchResult r = bench_registered_update(l.algo, {}, opt);
    ASSERT_GT(r.flops_per_update, 0.0);
    // Sums of integers far below 2^53: exact in double, so equal, not close.
    EXPECT_EQ(r.in_update_gemm_flops_per_update, r.flops_per_update);
    EXPECT_GT(r.in_update_gemm_share, 0.0);
    EXPECT_LE(r.in_update_gemm_share, 1.0);
  }
}

TEST(UpdateBench, PerGemmListsEachDistinctShapeOnceAndTimesEveryForcedScheduleWhenAsked) {
  for (bool schedules : {false, true}) {
    algos::UpdateBenchOptions opt;
    opt.fill = 600;
    opt.warmup_updates = 2;
    opt.seconds = 0.05;
    opt.per_gemm_seconds = 0.01;
    opt.per_gemm_schedules = schedules;
    const algos::UpdateBenchResult r = bench_registered_update("sac", {}, opt);
    ASSERT_FALSE(r.per_gemm.empty());
    int calls = 0;
    for (size_t i = 0; i < r.per_gemm.size(); ++i) {
      const auto& g = r.per_gemm[i];
      calls += g.count;
      EXPECT_GT(g.gflops, 0.0);
      for (size_t j = 0; j < i; ++j) EXPECT_FALSE(r.per_gemm[j].shape == g.shape) << "shape listed twice";
      ASSERT_EQ(g.schedule_gflops.size(), schedules ? 8u : 0u);
      for (double s : g.schedule_gflops) EXPECT_GT(s, 0.0);
    }
    EXPECT_EQ(calls, r.gemm_count);
  }
}

}  // namespace
}  // namespace rlrepro
