// EAC learns (issue 9): mean evaluation return >= 900 on InvertedPendulum-v4 within 30,000 env
// steps. Every hyperparameter is the EAC default (eac_settings.hpp: the replication's SAC-v1 base,
// 256-256, lr 3e-4, batch 256, tau 0.005, beta 0.2, first update and end of the random phase at
// 10,000 steps). The evaluation: 10 deterministic episodes every 1,000 steps; the test stops at the
// first evaluation that reaches the threshold ("within N steps"). Three seeds (0, 1, 2), each its own
// TEST so ctest -j runs them side by side; each must pass on its own. The runs are those of
// `rlrepro train --algo eac` with the same settings (tests/support/learning_loop.hpp); each prints
// its runtime and the diagnostics of the last 1,000 steps.
#include <chrono>
#include <cstdio>
#include <ctime>

#include <gtest/gtest.h>

#include "tests/support/learning_loop.hpp"

namespace rlrepro {
namespace {

int64_t steps_to_reach(const std::string& env_name, uint64_t seed, int64_t max_steps, double threshold) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const int64_t reached =
      testing::train_until(testing::learning_spec("eac", env_name, seed, max_steps, 10, {}), [&](const EvaluationRecord& e) {
        std::printf("%s seed %llu step %lld (%.0f s): eval return %.1f", env_name.c_str(), (unsigned long long)seed,
                    (long long)e.step, seconds(), e.eval.mean);
        for (size_t i = 0; i < e.diagnostic_names.size(); ++i)
          std::printf(" %s %.4g", e.diagnostic_names[i].c_str(), e.diagnostics[i]);
        std::printf("\n");
        std::fflush(stdout);
        return e.eval.mean >= threshold;
      });
  std::printf("%s seed %llu: %s at step %lld; wall %.1f s, CPU %.1f s\n", env_name.c_str(), (unsigned long long)seed,
              reached > 0 ? "threshold met" : "threshold NOT met", (long long)(reached > 0 ? reached : max_steps),
              seconds(), double(std::clock() - cpu0) / CLOCKS_PER_SEC);
  return reached;
}

void expect_inverted_pendulum_reaches_900(uint64_t seed) {
  const int64_t reached = steps_to_reach("InvertedPendulum-v4", seed, 30000, 900.0);
  EXPECT_GT(reached, 0) << "seed " << seed << ": no evaluation reached 900 within 30,000 steps";
}

TEST(EacLearning, InvertedPendulumSeed0) { expect_inverted_pendulum_reaches_900(0); }
TEST(EacLearning, InvertedPendulumSeed1) { expect_inverted_pendulum_reaches_900(1); }
TEST(EacLearning, InvertedPendulumSeed2) { expect_inverted_pendulum_reaches_900(2); }

}  // namespace
}  // namespace rlrepro
