// Short learning runs of the DQN family through the real training loop.
//  - DQN with RL Baselines3 Zoo's tuned CartPole-v1 settings (registered as dqn-zoo-cartpole, the
//    Zoo's own 5e4-step budget) reaches a mean evaluation return of at least 400 within 50,000 env
//    steps, for each of 3 seeds. Evaluations every 5,000 steps (instead of the loop's default 10,000,
//    to see when it gets there), 10 greedy episodes each; the Zoo settings are unchanged.
//  - D3QN with MinAtar's settings on MinAtar-Breakout-v0 for 3,000 steps, its schedule shrunk by
//    budget_scale 0.02 (learning from step 100, target copy every 20 steps): the conv path trains
//    without divergence and its diagnostics are finite. It tests that the code path works, not
//    that Breakout is learnt; the steps/s it prints are a measurement, not asserted.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "train/trainer.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rlrepro_learning_dqn_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

// curve.csv as columns by header name.
std::map<std::string, std::vector<double>> read_curve(const fs::path& p) {
  std::istringstream in(read_file(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    size_t i = 0;
    for (std::string c; std::getline(r, c, ',') && i < names.size(); ++i) cols[names[i]].push_back(std::stod(c));
  }
  return cols;
}

TrainOptions quiet() {
  TrainOptions o;
  o.progress = ProgressMode::Quiet;
  return o;
}

TEST(LearningDqn, ZooCartPoleReaches400Within50kStepsForThreeSeeds) {
  for (uint64_t seed : {0, 1, 2}) {
    TrainSpec spec;
    spec.algo = "dqn-zoo-cartpole";
    spec.env = "CartPole-v1";
    spec.seed = seed;
    spec.steps = 50000;
    spec.eval_every = 5000;
    spec.eval_episodes = 10;
    const fs::path dir = fresh_dir("cartpole_" + std::to_string(seed));
    const TrainResult r = train(spec, dir, quiet());
    ASSERT_EQ(r.status, "complete") << r.message;
    const auto curve = read_curve(dir / "curve.csv");
    const auto& ret = curve.at("eval_return_mean");
    double best = -1;
    int64_t best_step = -1;
    for (size_t i = 0; i < ret.size(); ++i)
      if (ret[i] > best) best = ret[i], best_step = static_cast<int64_t>(curve.at("env_step")[i]);
    std::printf("seed %llu: best eval mean %.1f at step %lld, final %.1f, wall %.1f s\n",
                static_cast<unsigned long long>(seed), best, static_cast<long long>(best_step), ret.back(), r.wall_s);
    EXPECT_GE(best, 400.0) << "seed " << seed;
  }
}

TEST(LearningDqn, D3qnTrainsOnMinAtarBreakoutThroughTheConvNet) {
  TrainSpec spec;
  spec.algo = "d3qn-minatar";
  spec.env = "MinAtar-Breakout-v0";
  spec.seed = 1;
  spec.steps = 3000;
  spec.eval_every = 1500;
  spec.eval_episodes = 2;
  spec.overrides = {"budget_scale=0.02"};
  const fs::path dir = fresh_dir("breakout");
  const auto t0 = std::chrono::steady_clock::now();
  const TrainResult r = train(spec, dir, quiet());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.status, "complete") << r.message;
  const auto curve = read_curve(dir / "curve.csv");
  ASSERT_EQ(curve.at("env_step").size(), 3u);  // evaluations at 0, 1500, 3000
  for (const char* name : {"loss", "q_mean", "grad_norm", "epsilon", "heldout_max_q"})
    EXPECT_TRUE(std::isfinite(curve.at(name).back())) << name;
  // 2,900 updates (steps 100..3000, batch 32) moved the held-out Q estimate off its initial value.
  EXPECT_NE(curve.at("heldout_max_q")[1], curve.at("heldout_max_q")[2]);
  std::printf("d3qn-minatar on MinAtar-Breakout-v0: 3000 steps in %.2f s (%.0f env steps/s incl. 2900 updates "
              "and 3 evaluations)\n",
              wall, 3000 / wall);
}

}  // namespace
}  // namespace rlrepro
