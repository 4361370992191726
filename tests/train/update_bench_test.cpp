// `rlrepro bench update` (algos/common/update_bench.hpp) on the four papers' off-policy learners:
// the FLOPs that each agent's UpdateCost lists (the cost model's count, written by hand from the
// networks) equal the FLOPs that nn::gemm itself counts during real updates (nn/gemm_tally.hpp),
// so every figure "of peak" that the benchmark prints rests on the products the update performs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "algos/common/update_bench.hpp"
#include "train/algo_registry.hpp"

namespace rlrepro {
namespace {

algos::UpdateBenchResult bench(const std::string& algo, bool minatar) {
  const AlgoEntry& entry = find_algo(algo);
  auto config = entry.make_config();
  algos::UpdateBenchOptions opt;
  opt.fill = 600;  // more than any of these learners' batch (256 at most)
  opt.warmup_updates = 2;
  opt.seconds = 0.05;
  if (minatar) {
    opt.obs_shape = {4, 10, 10};
    opt.discrete_actions = 6;
  }
  return algos::bench_update([&](const Space& obs, const Space& act) { return entry.make(*config, obs, act, 1); }, opt);
}

TEST(UpdateBench, EachLearnersListedGemmsAreTheProductsItsUpdatePerforms) {
  const struct {
    const char* algo;
    bool minatar;
  } learners[] = {{"sac", false},  {"sac-v1", false}, {"sac-per", false}, {"td3", false},          {"ddpg", false},
                  {"spac", false}, {"eac", false},    {"dqn-minatar", true}, {"d3qn-minatar", true}};
  for (const auto& l : learners) {
    SCOPED_TRACE(l.algo);
    const algos::UpdateBenchResult r = bench(l.algo, l.minatar);
    ASSERT_GT(r.flops_per_update, 0.0);
    // Sums of integers far below 2^53: exact in double, so equal, not close.
    EXPECT_EQ(r.in_update_gemm_flops_per_update, r.flops_per_update);
    EXPECT_GT(r.in_update_gemm_share, 0.0);
    EXPECT_LE(r.in_update_gemm_share, 1.0);
  }
}

}  // namespace
}  // namespace rlrepro
