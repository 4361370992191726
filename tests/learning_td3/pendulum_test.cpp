// Issue 6's learning check: TD3 and DDPG each reach a mean evaluation return of at least -250 on
// Pendulum-v1 within 15,000 env steps, for each of 3 seeds. The algorithms keep their paper
// defaults except for two things this test shortens, as the issue allows:
//   - the uniformly random start phase: 1,000 steps instead of sfujim/TD3's 25,000 (which is longer
//     than the whole 15,000-step budget);
//   - the evaluation schedule: every 5,000 steps (10 deterministic episodes each) instead of 10,000.
// "Reaches within 15,000 steps" is read as in the other learning tests (SAC, PPO, DQN): some
// evaluation at or before step 15,000 has a mean return of at least -250. The last evaluation is
// printed too: TD3's policy is not monotone here (seeds 0 and 2 were above -250 at 10k steps and
// below it at 15k on this machine), which the report should show rather than hide.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "train/trainer.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

class PendulumLearning : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PendulumLearning, ReachesMinus250Within15000Steps) {
  const auto& [algo, seed] = GetParam();
  const fs::path dir =
      fs::temp_directory_path() / ("rlrepro_learning_td3_" + std::to_string(::getpid())) / (algo + "_" + std::to_string(seed));
  fs::remove_all(dir);
  TrainSpec spec;
  spec.algo = algo;
  spec.env = "Pendulum-v1";
  spec.seed = static_cast<uint64_t>(seed);
  spec.steps = 15000;
  spec.eval_every = 5000;
  spec.eval_episodes = 10;
  spec.overrides = {"start_steps=1000"};
  TrainOptions opt;
  opt.progress = ProgressMode::Quiet;
  const TrainResult r = train(spec, dir, opt);
  std::ifstream curve(dir / "curve.csv");
  std::stringstream text;
  text << curve.rdbuf();
  std::cout << algo << " seed " << seed << ": status " << r.status << ", final eval return " << r.final_eval_return
            << ", wall " << r.wall_s << " s\n" << text.str();
  ASSERT_EQ(r.status, "complete") << r.message;
  double best = -1e300;
  std::string line;
  std::getline(text, line);  // header: env_step,eval_return_mean,...
  while (std::getline(text, line)) {
    const size_t comma = line.find(',');
    const long step = std::stol(line.substr(0, comma));
    if (step > 0 && step <= 15000) best = std::max(best, std::stod(line.substr(comma + 1)));
  }
  EXPECT_GE(best, -250.0) << algo << " seed " << seed << " never reached -250 (last: " << r.final_eval_return << ")";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Td3AndDdpg, PendulumLearning,
                         ::testing::Combine(::testing::Values("td3", "ddpg"), ::testing::Values(0, 1, 2)),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param) + "_seed" + std::to_string(std::get<1>(info.param));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace rlrepro
