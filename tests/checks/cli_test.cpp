// The `rlrepro tabular` and `rlrepro check` commands end to end, through the built binary
// (RLREPRO_BINARY, or <build>/bin/rlrepro). Skipped when the binary is not there.
#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct CommandOutput {
  int status;
  std::string out;
};

// RLREPRO_BINARY when set, else <build>/bin/rlrepro seen from ctest's working directory <build>/tests/checks.
std::string binary() {
  if (const char* bin = std::getenv("RLREPRO_BINARY")) return bin;
  return (std::filesystem::current_path() / "../../bin/rlrepro").lexically_normal().string();
}

CommandOutput run_rlrepro(const std::string& args) {
  std::string cmd = binary() + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(binary())) GTEST_SKIP() << "rlrepro binary not found at " << binary();
    dir_ = std::filesystem::temp_directory_path() / ("rlrepro_cli_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_;
};

TEST_F(Cli, GenerateSolveAndEmpowerment) {
  const auto f = (dir_ / "chain.json").string();
  ASSERT_EQ(run_rlrepro("tabular generate chain --states 5 --gamma 0.9 --out " + f).status, 0);
  // Hard optimum of the chain (reward 1 on entering the right end): V(4) = 1/(1-gamma) = 10.
  const CommandOutput solve = run_rlrepro("tabular solve --mdp " + f + " --operator hard");
  ASSERT_EQ(solve.status, 0);
  const auto j = nlohmann::json::parse(solve.out);
  EXPECT_NEAR(j["V"][4].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(j["Q"].size(), 5u);
  EXPECT_EQ(j["pi"][0].size(), 3u);
  EXPECT_GT(j["iterations"].get<int>(), 0);
  // --gamma overrides the file: gamma = 0.5 gives V(4) = 2.
  const auto half = nlohmann::json::parse(run_rlrepro("tabular solve --mdp " + f + " --gamma 0.5").out);
  EXPECT_NEAR(half["V"][4].get<double>(), 2.0, 1e-9);
  // 2-step empowerment of the left end: states {0, 1, 2} reachable, log2 3 bits.
  const auto e = nlohmann::json::parse(run_rlrepro("tabular empowerment --mdp " + f + " --horizon 2").out);
  EXPECT_NEAR(e["empowerment_bits"][0].get<double>(), std::log2(3.0), 1e-9);
  EXPECT_LT(e["gap"].get<double>(), 1e-9);
}

TEST_F(Cli, BadInputExitsNonZero) {
  EXPECT_NE(run_rlrepro("tabular solve --mdp " + (dir_ / "missing.json").string()).status, 0);
  EXPECT_NE(run_rlrepro("check no-such-check").status, 0);
  EXPECT_NE(run_rlrepro("check").status, 0);  // neither --all nor a name
}

TEST_F(Cli, CheckJsonAndList) {
  const CommandOutput list = run_rlrepro("check --list");
  ASSERT_EQ(list.status, 0);
  EXPECT_NE(list.out.find("per-sum-tree"), std::string::npos);
  const CommandOutput gae = run_rlrepro("check gae --json");
  ASSERT_EQ(gae.status, 0);
  const auto j = nlohmann::json::parse(gae.out);
  ASSERT_EQ(j.size(), 1u);
  for (const char* key : {"name", "claim", "expected", "measured", "tolerance", "pass"}) EXPECT_TRUE(j[0].contains(key)) << key;
  EXPECT_TRUE(j[0]["pass"].get<bool>());
}

}  // namespace
