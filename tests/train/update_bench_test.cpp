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

}  // namespace
}  // namespace rlrepro
