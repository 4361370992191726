// SPAC learns (issue 9):
//   - MultiGoal-v0, spac-mixture (4 Gaussians, 100-100, the paper's multi-goal setting): at least 80%
//     of 20 deterministic evaluation episodes end by reaching a goal (termination, +10) at some
//     evaluation within 10,000 env steps (1,000 random start steps; 30-step episodes). Three seeds
//     (0, 1, 2), each its own TEST so ctest -j runs them side by side; each must pass on its own.
//   - InvertedPendulum-v4, spac (Gaussian, 256-256): issue 9's threshold and budget, a mean
//     evaluation return >= 950 within 30,000 steps (5,000 random start steps, as SAC's learning
//     test), asserted of the median of five seeds (100-104): at least three of the five reach it.
// Every other hyperparameter is the registered default (SAC's where the paper is silent, alpha 0.2).
// Evaluation every 1,000 steps; a run stops at the first evaluation that meets the threshold. The
// runs are those of `rlrepro train` with the same settings (tests/support/learning_loop.hpp). Each
// test prints its wall and CPU time (neither is asserted).
//
// Why InvertedPendulum asserts the median of five seeds and not each of three. How fast SPAC reaches
// 950 here depends strongly on the run's random streams: its policy is an unsquashed Gaussian clipped
// to the unit box, the sparse Tsallis bonus alpha/2 (1 - int pi^2) grows with every std while the
// critic of clipped actions hardly charges for it, so the std sits at the log-std clamp exp(2) and the
// mean learns through a likelihood-ratio gradient of high variance. A seed study
// (tools/spac_inverted_pendulum_reach.sh, seeds 0-29 with these settings, at commit 101f0ba) gave the
// first step at 950 a median of 23,000 (quartiles 21,000-26,000) and 4 of 30 seeds past 30,000
// (33,000-40,000): the criterion holds per seed with probability about 0.87 (Wilson 95% [0.70, 0.95]).
// A copy of the earlier training loop, whose streams differ, gave 21 of 30 (not distinguishable from
// the real loop: Fisher p = 0.21); its seeds 0-2 happened to pass, which is why these tests ran on it.
// "Each of three fixed seeds" therefore fails an implementation that learns like ours on about a third
// of the changes that move its streams (1 - 0.87^3 = 0.35); seed 0 of the real loop (34,000) is one
// such case. "At least three of five" fails it with probability 0.02 at the measured rate (0.16 at the
// interval's lower end, 0.70), and a regression that halves the per-seed rate to 0.43 with 0.63
// (binomial). The seeds 100-104 were fixed before any run of them: seeds 0-29 calibrated the test.
#include <chrono>
#include <cstdio>
#include <ctime>

#include <gtest/gtest.h>

#include "tests/support/learning_loop.hpp"

namespace rlrepro {
namespace {

// The env step of the first evaluation that `good` accepts, or -1.
template <typename Good>
int64_t steps_to(const TrainSpec& spec, Good good) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const int64_t reached = testing::train_until(spec, [&](const EvaluationRecord& e) {
    std::printf("%s seed %llu step %lld: eval return %.1f, terminated (MultiGoal: goal) %.0f%%, E_pi[pi] %.3g, std %.3g\n",
                spec.env.c_str(), (unsigned long long)spec.seed, (long long)e.step, e.eval.mean,
                100 * e.eval.terminated_fraction, e.diagnostic("pi_sq_mean"), e.diagnostic("policy_std"));
    std::fflush(stdout);
    return good(e.eval);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::printf("%s seed %llu: %s at step %lld; wall %.1f s, CPU %.1f s\n", spec.env.c_str(),
              (unsigned long long)spec.seed, reached > 0 ? "threshold met" : "threshold NOT met",
              (long long)(reached > 0 ? reached : spec.steps), wall, cpu);
  return reached;
}

void expect_multigoal_reaches_goals(uint64_t seed) {
  // spac-mixture: 4 Gaussians and 100-100 networks, the paper's multi-goal setting
  const TrainSpec spec = testing::learning_spec("spac-mixture", "MultiGoal-v0", seed, 10000, 20, {"start_steps=1000"});
  const int64_t reached = steps_to(spec, [](const EvalStats& e) { return e.terminated_fraction >= 0.8; });
  EXPECT_GT(reached, 0) << "seed " << seed << ": no evaluation reached a goal in 80% of episodes within 10,000 steps";
}

// Seeds 100-104 in turn, each until its first evaluation at 950 or 30,000 steps; stops as soon as
// three have reached it or three have not (the rest cannot change the median).
void expect_inverted_pendulum_median_seed_reaches_950() {
  int reached = 0, missed = 0;
  for (uint64_t seed = 100; seed <= 104 && reached < 3 && missed < 3; ++seed) {
    const TrainSpec spec = testing::learning_spec("spac", "InvertedPendulum-v4", seed, 30000, 10, {"start_steps=5000"});
    (steps_to(spec, [](const EvalStats& e) { return e.mean >= 950; }) > 0 ? reached : missed) += 1;
  }
  EXPECT_GE(reached, 3) << missed << " of seeds 100-104 did not reach 950 within 30,000 steps (the median seed must)";
}

TEST(SpacLearning, MultiGoalReachesGoalsSeed0) { expect_multigoal_reaches_goals(0); }
TEST(SpacLearning, MultiGoalReachesGoalsSeed1) { expect_multigoal_reaches_goals(1); }
TEST(SpacLearning, MultiGoalReachesGoalsSeed2) { expect_multigoal_reaches_goals(2); }
TEST(SpacLearning, InvertedPendulumMedianOfFiveSeedsReaches950Within30kSteps) {
  expect_inverted_pendulum_median_seed_reaches_950();
}

}  // namespace
}  // namespace rlrepro
