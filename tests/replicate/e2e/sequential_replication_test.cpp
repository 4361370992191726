// A sequential budget end to end (tests/support/sequential_paper.hpp: runs of the random policy,
// a fraction of a second each): `rlrepro replicate` runs stage 1 for every pair, then new seeds
// only for the pairs of comparisons still open; the decisions, their interims and the runs per
// pair are the ones worked out in the paper's comment. It resumes after an interruption at any
// point (runs deleted as if killed before they finished, and a real SIGKILL) with the same result,
// and --dry-run prints the worst and the expected cost of the later stages.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "tests/support/sequential_paper.hpp"
#include "tests/support/shell.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using rlrepro::testing::run_bounded;

namespace {

struct Dirs {
  fs::path root, runs, results, reports;
  // The paper, budget and folders, as every subcommand takes them.
  std::string paths() const {
    return " --paper seq --budget staged --runs-dir " + runs.string() + " --results-dir " + results.string() +
           " --reports-dir " + reports.string();
  }
  std::string flags() const { return paths() + " --jobs 2 --no-figures"; }
  // The environment prefix of a command line: the test paper's source folder.
  std::string source_env() const { return "RLREPRO_SOURCE_DIR=" + (root / "source").string() + " "; }
};

Dirs make_dirs(const std::string& name) {
  Dirs d;
  d.root = fs::temp_directory_path() / ("rlrepro_seq_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d.root);
  d.runs = d.root / "runs";
  d.results = d.root / "results";
  d.reports = d.root / "reports";
  rlrepro::testing::sequential_paper(d.root);
  return d;
}

std::string binary() {
  const char* b = std::getenv("RLREPRO_BINARY");
  return b ? b : "";
}

// Per claim id: verdict, AdaStop decision and interim.
std::map<std::string, std::string> outcome(const json& claims) {
  std::map<std::string, std::string> out;
  for (const auto& c : claims["claims"])
    for (const auto& r : c["rows"]) {
      std::string s = r.value("verdict", "");
      if (r.contains("adastop")) s += " / " + r["adastop"].value("decision", "") + " at " + std::to_string(r["adastop"].value("interim", 0));
      out[c.value("id", "")] = s;
    }
  return out;
}

json claims_of(const Dirs& d) { return json::parse(rlrepro::read_file(d.results / "seq" / "staged" / "claims.json")); }

// Runs per seed of each (group, env), from the run folders' config.json.
std::map<std::string, int> runs_per_pair(const Dirs& d) {
  std::map<std::string, int> out;
  for (const auto& e : fs::directory_iterator(d.runs / "seq")) {
    if (!fs::exists(e.path() / "final.json")) continue;
    const json c = json::parse(rlrepro::read_file(e.path() / "config.json"));
    ++out[c["spec"].value("env", "")];
  }
  return out;
}

const std::map<std::string, std::string> kExpected = {
    {"cartpole-above-pendulum", "reproduced / larger at 2"},
    {"twins-differ", "inconclusive / equal at 3"},
    {"cartpole-above-5", "reproduced"},
};

}  // namespace

TEST(SequentialBudget, RunsLaterStagesOnlyForOpenComparisons) {
  if (binary().empty()) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const Dirs d = make_dirs("stages");
  const std::string src = d.source_env();
  std::string out;
  ASSERT_EQ(run_bounded(src + binary() + " replicate --dry-run" + d.flags(), out, 60), 0) << out;
  EXPECT_NE(out.find("cost at most 12 runs"), std::string::npos) << out;  // stages 2, 3 for both open specs
  ASSERT_EQ(run_bounded(src + binary() + " replicate" + d.flags(), out, 300), 0) << out;
  const json c = claims_of(d);
  EXPECT_EQ(outcome(c), kExpected) << out;
  EXPECT_EQ(c["sequential"].value("interims_run", 0), 3);
  EXPECT_TRUE(c["sequential"].value("done", false));
  // Stage 1 and 2 for CartPole (decided at 2); every stage for Pendulum (random2 shares its runs).
  EXPECT_EQ(runs_per_pair(d), (std::map<std::string, int>{{"CartPole-v1", 6}, {"Pendulum-v1", 9}}));
  // alpha split by the numbers of rows: 2 comparisons, 1 other row.
  EXPECT_DOUBLE_EQ(c["sequential"].value("alpha_comparisons", 0.0), 0.05 * 2 / 3);
  const std::string md = rlrepro::read_file(d.reports / "staged" / "seq.md");
  EXPECT_NE(md.find("## Sequential design"), std::string::npos);
  EXPECT_NE(md.find("| 2 | 6 |"), std::string::npos) << md;  // interim 2 at 6 seeds per group
  fs::remove_all(d.root);
}

TEST(SequentialBudget, ResumesAfterAnInterruptionAtAnyPointWithTheSameResult) {
  if (binary().empty()) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const Dirs d = make_dirs("resume");
  const std::string src = d.source_env();
  std::string out;
  ASSERT_EQ(run_bounded(src + binary() + " replicate" + d.flags(), out, 300), 0) << out;
  const json first = claims_of(d);
  // As if killed before these runs finished: every stage-3 run and part of stage 2 lose final.json.
  for (const auto& e : fs::directory_iterator(d.runs / "seq")) {
    const json cfg = json::parse(rlrepro::read_file(e.path() / "config.json"));
    const uint64_t seed = cfg["spec"].value("seed", 0ULL);
    if (seed >= 5) fs::remove(e.path() / "final.json");
  }
  ASSERT_EQ(run_bounded(src + binary() + " replicate" + d.flags(), out, 300), 0) << out;
  EXPECT_NE(out.find("running 2 with"), std::string::npos) << out;  // seed 5 of both envs in stage 2
  const json second = claims_of(d);
  EXPECT_EQ(outcome(second), outcome(first));
  EXPECT_EQ(second["sequential"]["boundaries"], first["sequential"]["boundaries"]);

  // A real kill, at whatever point the replicate has reached after 0.3 s, then a rerun.
  const Dirs k = make_dirs("kill");
  const std::string ksrc = k.source_env();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", (ksrc + "exec " + binary() + " replicate" + k.flags() + " > /dev/null 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_EQ(run_bounded(ksrc + binary() + " replicate" + k.flags(), out, 300), 0) << out;
  EXPECT_EQ(outcome(claims_of(k)), kExpected) << out;
  EXPECT_EQ(claims_of(k)["sequential"]["boundaries"], first["sequential"]["boundaries"]);
  fs::remove_all(d.root);
  fs::remove_all(k.root);
}

// `rlrepro archive` of a sequential budget copies the runs of every stage that ran (stage 1 alone
// would rebuild interim 1 only), and analyse from the archive alone gives the same decisions.
TEST(SequentialBudget, TheArchiveHoldsEveryStagesRunsAndRebuildsTheSameDecisions) {
  if (binary().empty()) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const Dirs d = make_dirs("archive");
  const std::string src = d.source_env();
  std::string out;
  ASSERT_EQ(run_bounded(src + binary() + " replicate" + d.flags(), out, 300), 0) << out;
  const fs::path archive = d.root / "archive";
  ASSERT_EQ(run_bounded(src + binary() + " archive" + d.paths() + " --out " + archive.string(), out, 60), 0) << out;
  // 6 CartPole and 9 Pendulum runs (the test above), each folder once.
  int folders = 0;
  for (const auto& e : fs::directory_iterator(archive / "seq"))
    if (e.is_directory()) ++folders;
  EXPECT_EQ(folders, 15) << out;
  const fs::path results2 = d.root / "results2";
  ASSERT_EQ(run_bounded(src + binary() + " analyze --paper seq --budget staged --runs-dir " + archive.string() +
                            " --results-dir " + results2.string(),
                        out, 60),
            0)
      << out;
  const json rebuilt = json::parse(rlrepro::read_file(results2 / "seq" / "staged" / "claims.json"));
  EXPECT_EQ(outcome(rebuilt), kExpected);
  EXPECT_EQ(rebuilt["sequential"]["boundaries"], claims_of(d)["sequential"]["boundaries"]);
  EXPECT_EQ(rebuilt["sequential"].value("interims_run", 0), 3);
  fs::remove_all(d.root);
}
