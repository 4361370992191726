// SAC learns (issue 6): mean evaluation return >= -250 on Pendulum-v1 within 15,000 env steps for
// each of 3 seeds, and >= 950 on InvertedPendulum-v4 within 30,000 steps with 5,000 random steps.
// Every hyperparameter is the paper default (256-256, lr 3e-4, batch 256, tau 0.005, auto alpha,
// one update per step) except, as the issue allows:
//   - Pendulum: start_steps 1,000 instead of 10,000 (the random start phase; updates begin there);
//   - the evaluation schedule: 10 deterministic episodes every 1,000 steps, and the test stops at
//     the first evaluation that reaches the threshold ("within N steps"), which keeps it short.
// The runs are those of `rlrepro train --algo sac` with the same settings (tests/support/learning_loop.hpp).
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/support/learning_loop.hpp"

namespace rlrepro {
namespace {

// Returns the env step of the first evaluation at or above `threshold`, or -1.
int64_t steps_to_reach(const std::string& env_name, int64_t start_steps, uint64_t seed, int64_t max_steps,
                       double threshold) {
  const TrainSpec spec = testing::learning_spec("sac", env_name, seed, max_steps, 10,
                                                {"start_steps=" + std::to_string(start_steps)});
  return testing::train_until(spec, [&](const EvaluationRecord& e) {
    std::printf("%s seed %llu step %lld: eval return %.1f\n", env_name.c_str(), (unsigned long long)seed,
                (long long)e.step, e.eval.mean);
    std::fflush(stdout);
    return e.eval.mean >= threshold;
  });
}

void pendulum(uint64_t seed) {
  const int64_t reached = steps_to_reach("Pendulum-v1", 1000, seed, 15000, -250.0);
  EXPECT_GT(reached, 0) << "no evaluation reached -250 within 15,000 steps";
}

TEST(SacLearning, PendulumSeed1) { pendulum(1); }
TEST(SacLearning, PendulumSeed2) { pendulum(2); }
TEST(SacLearning, PendulumSeed3) { pendulum(3); }

TEST(SacLearning, InvertedPendulum) {
  const int64_t reached = steps_to_reach("InvertedPendulum-v4", 5000, 1, 30000, 950.0);  // the start_steps
  EXPECT_GT(reached, 0) << "no evaluation reached 950 within 30,000 steps";
}

}  // namespace
}  // namespace rlrepro
