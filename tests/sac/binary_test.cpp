// Through the real `rlrepro` binary (ctest sets RLREPRO_BINARY): a run killed with SIGKILL after its
// first checkpoint and resumed gives a curve.csv bit-identical to an uninterrupted run; a diverging
// run ends with status "diverged" naming the step and the quantity; bad --set keys are errors
// naming the key.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

std::string binary() {
  const char* b = std::getenv("RLREPRO_BINARY");
  return b ? b : "";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rlrepro_sac_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

// Starts the binary with args, stdout/stderr to `log`; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> full = {binary()};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : full) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log) { return wait_exit(spawn(args, log)); }

std::vector<std::string> train_args(const fs::path& out) {
  // Small but real: 64-64 nets, 1000 random steps, then one update per step (batch 64).
  return {"train", "--algo", "sac", "--env", "Pendulum-v1", "--seed", "5", "--steps", "4000", "--set", "hidden=64,64",
          "--set", "batch_size=64", "--set", "start_steps=1000", "--checkpoint-every", "1000", "--eval-every", "1000",
          "--eval-episodes", "2", "--quiet", "--out", out.string()};
}

TEST(SacBinary, KilledAndResumedRunReproducesTheUninterruptedCurve) {
  if (binary().empty() || !fs::exists(binary())) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const fs::path full = fresh_dir("full"), killed = fresh_dir("killed");
  ASSERT_EQ(run(train_args(full), full.string() + ".log"), 0) << rlrepro::read_file(full.string() + ".log");

  fs::create_directories(killed);
  const pid_t pid = spawn(train_args(killed), killed.string() + ".log");
  ASSERT_GT(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(killed / "checkpoint.bin")) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120)) << "no checkpoint appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  // The kill must land mid-run, or this test would prove nothing.
  ASSERT_FALSE(fs::exists(killed / "final.json")) << "the run finished before it could be killed";

  std::vector<std::string> resume = train_args(killed);
  resume.push_back("--resume");
  ASSERT_EQ(run(resume, killed.string() + ".log"), 0) << rlrepro::read_file(killed.string() + ".log");
  const std::string a = rlrepro::read_file(full / "curve.csv"), b = rlrepro::read_file(killed / "curve.csv");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 6);  // header + evaluations at 0, 1000, ..., 4000
  EXPECT_TRUE(a == b) << "uninterrupted:\n" << a << "\nresumed:\n" << b;
  fs::remove_all(full);
  fs::remove_all(killed);
}

TEST(SacBinary, DivergingRunIsRecordedWithStepAndQuantity) {
  if (binary().empty() || !fs::exists(binary())) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const fs::path out = fresh_dir("diverge");
  // Adam moves every parameter by about lr per step: lr = 1e30 overflows float32 within a few updates.
  const int rc = run({"train", "--algo", "sac", "--env", "Pendulum-v1", "--steps", "600", "--set", "lr=1e30", "--set",
                      "hidden=16,16", "--set", "batch_size=16", "--set", "start_steps=200", "--eval-every", "600",
                      "--eval-episodes", "1", "--quiet", "--out", out.string()},
                     out.string() + ".log");
  EXPECT_NE(rc, 0);
  const auto final_json = nlohmann::json::parse(rlrepro::read_file(out / "final.json"));
  EXPECT_EQ(final_json["status"], "diverged");
  const std::string message = final_json["message"];
  // The first update (env step 200) moves the critics by about 1e30 per parameter, so the actor's
  // Q(s, a~) right after it overflows: the first finiteness check to fail is the actor loss.
  EXPECT_NE(message.find("step 200: "), std::string::npos) << message;
  EXPECT_NE(message.find("actor loss is not finite"), std::string::npos) << message;
  fs::remove_all(out);
}

TEST(SacBinary, UnknownKeyAndWrongTypeAreErrorsNamingTheKey) {
  if (binary().empty() || !fs::exists(binary())) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  for (const auto& [assignment, key] : std::vector<std::pair<std::string, std::string>>{
           {"no_such_key=1", "no_such_key"}, {"batch_size=many", "batch_size"}, {"auto_alpha=maybe", "auto_alpha"}}) {
    const fs::path out = fresh_dir("badkey");
    const fs::path log = out.string() + ".log";
    const int rc = run({"train", "--algo", "sac", "--env", "Pendulum-v1", "--steps", "10", "--set", assignment,
                        "--quiet", "--out", out.string()},
                       log);
    EXPECT_NE(rc, 0) << assignment;
    const std::string text = rlrepro::read_file(log);
    EXPECT_NE(text.find(key), std::string::npos) << text;
    fs::remove_all(out);
    fs::remove(log);
  }
}

}  // namespace
