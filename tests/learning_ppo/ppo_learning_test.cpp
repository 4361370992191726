// Short learning runs of PPO with the community MuJoCo defaults (`ppo`: SB3 / Baselines settings,
// the configuration meant for MuJoCo), the papers' evaluation schedule (every 10,000 steps, 10
// deterministic episodes), nothing tuned for the test.
//  - InvertedPendulum-v4: some evaluation within 100,000 steps reaches a mean return >= 950
//    (issue 7), for each of 3 seeds.
//  - CartPole-v1: some evaluation within 100,000 steps reaches >= 475, Gymnasium's reward_threshold
//    for CartPole-v1, for each of 3 seeds.
// Measured on the 2-core dev VM (Release, other builds running): about 4-11 s per InvertedPendulum
// run and 3 s per CartPole run, i.e. well under a minute for the whole binary on one core.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "train/trainer.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

// The eval_return_mean column of curve.csv (second column), one entry per evaluation.
std::vector<double> eval_means(const fs::path& curve) {
  std::istringstream in(read_file(curve));
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> out;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    out.push_back(std::stod(line.substr(a + 1, b - a - 1)));
  }
  return out;
}

void expect_reaches(const std::string& algo, const std::string& env, int64_t steps, double threshold) {
  const fs::path root = fs::temp_directory_path() / ("rlrepro_learning_ppo_" + std::to_string(::getpid()));
  for (uint64_t seed : {1, 2, 3}) {
    TrainSpec spec;
    spec.algo = algo;
    spec.env = env;
    spec.seed = seed;
    spec.steps = steps;
    spec.eval_every = 10000;
    spec.eval_episodes = 10;
    TrainOptions quiet;
    quiet.progress = ProgressMode::Quiet;
    const fs::path dir = root / (env + "_" + std::to_string(seed));
    fs::remove_all(dir);
    const auto t0 = std::chrono::steady_clock::now();
    const TrainResult r = train(spec, dir, quiet);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.status, "complete") << r.message;
    const std::vector<double> evals = eval_means(dir / "curve.csv");
    const double best = *std::max_element(evals.begin(), evals.end());
    std::printf("%s on %s seed %llu: best eval %.1f, final eval %.1f, %.1f s\n", algo.c_str(), env.c_str(),
                static_cast<unsigned long long>(seed), best, evals.back(), wall);
    EXPECT_GE(best, threshold) << algo << " on " << env << " seed " << seed;
  }
  fs::remove_all(root);
}

TEST(PpoLearning, InvertedPendulumReaches950Within100kSteps) {
  expect_reaches("ppo", "InvertedPendulum-v4", 100000, 950.0);
}

TEST(PpoLearning, CartPoleReachesGymnasiumThresholdWithin100kSteps) {
  expect_reaches("ppo", "CartPole-v1", 100000, 475.0);
}

}  // namespace
}  // namespace rlrepro
