// SAC learns (issue 6): mean evaluation return >= -250 on Pendulum-v1 within 15,000 env steps for
// each of 3 seeds, and >= 950 on InvertedPendulum-v4 within 30,000 steps with 5,000 random steps.
// Every hyperparameter is the paper default (256-256, lr 3e-4, batch 256, tau 0.005, auto alpha,
// one update per step) except, as the issue allows:
//   - Pendulum: start_steps 1,000 instead of 10,000 (the random start phase; updates begin there);
//   - the evaluation schedule: 10 deterministic episodes every 1,000 steps, and the test stops at
//     the first evaluation that reaches the threshold ("within N steps"), which keeps it short.
// The loop mirrors impl/train/trainer.cpp (random start, act, observe, update, separate eval env).
#include <cstdio>

#include <gtest/gtest.h>

#include "algos/sac/sac_agent.hpp"
#include "core/cpu_cache.hpp"
#include "envs/registry.hpp"
#include "tests/support/learning_loop.hpp"

namespace rlrepro::algos {
namespace {

// Returns the env step of the first evaluation at or above `threshold`, or -1.
int64_t steps_to_reach(const std::string& env_name, SacSettings s, uint64_t seed, int64_t max_steps, double threshold) {
  configure_eigen_caches();
  auto env = make_env(env_name);
  auto eval_env = make_env(env_name);
  auto agent = make_sac_agent(s, env->observation_space(), env->action_space(), seed);
  return testing::train_until(*agent, *env, *eval_env, seed, max_steps, 10,
                              [&](int64_t step, const testing::Evaluation& e, Diagnostics&) {
                                std::printf("%s seed %llu step %lld: eval return %.1f\n", env_name.c_str(),
                                            (unsigned long long)seed, (long long)step, e.mean_return);
                                std::fflush(stdout);
                                return e.mean_return >= threshold;
                              });
}

void pendulum(uint64_t seed) {
  SacSettings s;  // paper defaults
  s.start_steps = 1000;
  const int64_t reached = steps_to_reach("Pendulum-v1", s, seed, 15000, -250.0);
  EXPECT_GT(reached, 0) << "no evaluation reached -250 within 15,000 steps";
}

TEST(SacLearning, PendulumSeed1) { pendulum(1); }
TEST(SacLearning, PendulumSeed2) { pendulum(2); }
TEST(SacLearning, PendulumSeed3) { pendulum(3); }

TEST(SacLearning, InvertedPendulum) {
  SacSettings s;
  s.start_steps = 5000;  // the setting
  const int64_t reached = steps_to_reach("InvertedPendulum-v4", s, 1, 30000, 950.0);
  EXPECT_GT(reached, 0) << "no evaluation reached 950 within 30,000 steps";
}

}  // namespace
}  // namespace rlrepro::algos
