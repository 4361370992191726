// Runs the built rlrepro binary: `env list` and `env rollout` on Pendulum-v1, whose CSV is checked
// against values computed here by hand from Gymnasium's equations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "envs/registry.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

std::string binary() {
  const char* b = std::getenv("RLREPRO_BINARY");
  return b ? b : RLREPRO_BINARY_FALLBACK;
}

fs::path scratch(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rlrepro_cli_env_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& args, const fs::path& out) {
  return std::system((binary() + " " + args + " > " + out.string() + " 2>&1").c_str());
}

std::vector<std::vector<std::string>> csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliEnv, ListNamesEveryRegisteredEnv) {
  const auto out = scratch("list.txt");
  ASSERT_EQ(run("env list", out), 0) << slurp(out);
  const std::string text = slurp(out);
  for (const auto& n : env_names()) EXPECT_NE(text.find(n), std::string::npos) << n;
}

TEST(CliEnv, PendulumRolloutZeroActionsStaysUpright) {
  const auto actions = scratch("zero.csv"), out = scratch("zero_out.csv"), log = scratch("zero.log");
  {
    std::ofstream a(actions);
    a << "torque\n";
    for (int i = 0; i < 5; ++i) a << "0\n";
  }
  ASSERT_EQ(run("env rollout --env Pendulum-v1 --actions " + actions.string() + " --out " + out.string() +
                    " --reset-noise-scale 0",
                log),
            0)
      << slurp(log);
  const auto rows = csv(slurp(out));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "reward", "terminated", "truncated", "obs_0", "obs_1", "obs_2"}));
  // theta = theta_dot = 0 and u = 0: sin 0 = 0 keeps it there; cost 0, so reward -0.
  for (int t = 1; t <= 5; ++t) {
    ASSERT_EQ(rows[t].size(), 7u);
    EXPECT_EQ(rows[t][0], std::to_string(t));
    EXPECT_EQ(std::stod(rows[t][1]), 0.0);
    EXPECT_EQ(rows[t][2], "0");
    EXPECT_EQ(rows[t][3], "0");
    EXPECT_EQ(std::stod(rows[t][4]), 1.0);
    EXPECT_EQ(std::stod(rows[t][5]), 0.0);
    EXPECT_EQ(std::stod(rows[t][6]), 0.0);
  }
}

TEST(CliEnv, PendulumRolloutTorqueMatchesHandComputation) {
  const auto actions = scratch("torque.csv"), out = scratch("torque_out.csv"), log = scratch("torque.log");
  {
    std::ofstream a(actions);
    a << "1.5\n-3\n";  // -3 is clipped to -2
    for (int i = 0; i < 250; ++i) a << "0\n";
  }
  ASSERT_EQ(run("env rollout --env Pendulum-v1 --actions " + actions.string() + " --out " + out.string() +
                    " --reset-noise-scale 0 --seed 4",
                log),
            0)
      << slurp(log);
  const auto rows = csv(slurp(out));
  // Step 1 from (0, 0), u = 1.5: cost 0.001 * 2.25; theta_dot = 3 * 1.5 * 0.05; theta = theta_dot * 0.05.
  const double thd1 = 0.225, th1 = thd1 * 0.05;
  EXPECT_DOUBLE_EQ(std::stod(rows[1][1]), -0.00225);
  EXPECT_EQ(std::stod(rows[1][4]), double(float(std::cos(th1))));
  EXPECT_EQ(std::stod(rows[1][5]), double(float(std::sin(th1))));
  EXPECT_EQ(std::stod(rows[1][6]), double(float(thd1)));
  // Step 2, u = -2: cost th1^2 + 0.1 thd1^2 + 0.004; theta_dot = thd1 + (15 sin th1 - 6) 0.05.
  const double thd2 = thd1 + (15 * std::sin(th1) - 6) * 0.05, th2 = th1 + thd2 * 0.05;
  EXPECT_DOUBLE_EQ(std::stod(rows[2][1]), -(th1 * th1 + 0.1 * thd1 * thd1 + 0.004));
  EXPECT_EQ(std::stod(rows[2][4]), double(float(std::cos(th2))));
  EXPECT_EQ(std::stod(rows[2][6]), double(float(thd2)));
  // 252 actions, but the rollout stops after the truncated row 200.
  ASSERT_EQ(rows.size(), 201u);
  EXPECT_EQ(rows[200][0], "200");
  EXPECT_EQ(rows[200][2], "0");
  EXPECT_EQ(rows[200][3], "1");
  EXPECT_EQ(rows[199][3], "0");
}

TEST(CliEnv, BadInputsFailWithAMessage) {
  const auto log = scratch("bad.log");
  EXPECT_NE(run("env info NoSuchEnv-v0", log), 0);
  EXPECT_NE(slurp(log).find("Pendulum-v1"), std::string::npos);  // lists the known names
  EXPECT_NE(run("env info Pendulum-v1 --opt gravity=3", log), 0);
  EXPECT_NE(slurp(log).find("gravity"), std::string::npos);
}

TEST(CliEnv, BenchPrintsTheRatioLine) {
  const auto log = scratch("bench.log");
  ASSERT_EQ(run("env bench --env CartPole-v1 --steps 20000", log), 0) << slurp(log);
  std::istringstream in(slurp(log));
  std::string line, last;
  while (std::getline(in, line)) last = line;
  double x = 0, y = 0, z = 0;
  ASSERT_EQ(std::sscanf(last.c_str(), "env=CartPole-v1 env_steps_per_s=%lf raw_env_steps_per_s=%lf overhead_ratio=%lf",
                        &x, &y, &z),
            3)
      << last;
  EXPECT_GT(x, 0);
  EXPECT_GT(y, 0);
  EXPECT_NEAR(z, y / x, 1e-9 * z);
}

TEST(CliEnv, RewardMapAndRenderWriteFiles) {
  const auto map = scratch("map.csv"), log = scratch("map.log"), dir = scratch("frames");
  ASSERT_EQ(run("env reward-map --env MultiGoalRepulsive-v0 --out " + map.string() + " --grid 11 --range 3", log), 0)
      << slurp(log);
  EXPECT_EQ(csv(slurp(map)).size(), 1u + 121u);
  ASSERT_EQ(run("env render --env MinAtar-Breakout-v0 --steps 20 --every 5 --out " + dir.string(), log), 0) << slurp(log);
  EXPECT_TRUE(fs::exists(dir / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(dir / "frame_00020.png"));
  EXPECT_TRUE(fs::exists(dir / "contact_sheet.png"));
  EXPECT_NE(run("env reward-map --env Pendulum-v1 --out " + map.string(), log), 0);
}

}  // namespace
}  // namespace rlrepro
