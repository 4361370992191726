// The local executor with a stand-in for `rlrepro train` (a shell script), so the pool, crash
// isolation and outcome collection are tested without training anything; and the run index read
// back from such folders.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include "core/atomic_file.hpp"
#include "replicate/claim_evaluation.hpp"
#include "core/error.hpp"
#include "execute/console_progress.hpp"
#include "replicate/engine.hpp"
#include "execute/local_executor.hpp"
#include "replicate/run_index.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

// Writes final.json (and a curve) for seeds 0/1, crashes without one for seed 2 (read from the
// --spec file the executor wrote), and records start and end times so the test can see two jobs
// overlap.
const char* kScript = R"(#!/bin/sh
out=""; spec=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift;;
    --spec) spec="$2"; shift;;
  esac
  shift
done
seed=$(sed -n 's/^ *"seed": \([0-9]*\).*/\1/p' "$spec")
date +%s%N > "$out/start"
sleep 0.3
if [ "$seed" = "2" ]; then echo "boom: simulated crash" >&2; exit 9; fi
printf 'env_step,eval_return_mean\n0,1\n10,%s\n' "$seed" > "$out/curve.csv"
printf '{"status":"complete","env_steps":10,"final_eval_return":1,"wall_s":0.3,"message":""}' > "$out/final.json"
date +%s%N > "$out/end"
)";

struct Silent : rp::ExecutionObserver {
  int started_count = 0, finished_count = 0;
  void started(size_t) override { ++started_count; }
  void finished(size_t, const rp::JobOutcome&) override { ++finished_count; }
};

rp::RunJob job(const fs::path& root, uint64_t seed) {
  rp::RunJob j;
  j.label = "seed " + std::to_string(seed);
  j.spec.algo = "random";
  j.spec.env = "Pendulum-v1";
  j.spec.seed = seed;
  j.spec.steps = 10;
  j.spec.overrides = {"hidden=4,4"};
  j.spec.env_options = {{"g", 9.81}};
  j.dir = root / ("run" + std::to_string(seed));
  return j;
}

long long read_ns(const fs::path& p) { return std::stoll(rlrepro::read_file(p)); }

}  // namespace

TEST(Executor, TheChildReadsTheWholeSpecFromOneFileInItsRunFolder) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_exec_spec");
  const rp::RunJob j = job(root, 3);
  const std::vector<std::string> expected = {"train", "--spec", (j.dir / "spec.json").string(), "--out", j.dir.string(),
                                             "--resume", "--quiet"};
  EXPECT_EQ(rp::train_arguments(j), expected);
  rp::write_spec_file(j);
  // The file is the spec, every field (env options at full precision): reading it back gives the
  // spec the engine hashed.
  const json written = json::parse(rlrepro::read_file(j.dir / "spec.json"));
  EXPECT_EQ(written, j.spec.to_json());
  const rlrepro::TrainSpec back = rlrepro::TrainSpec::from_json(written);
  EXPECT_EQ(back.to_json(), j.spec.to_json());
  EXPECT_EQ(back.env_options.at("g"), 9.81);
  EXPECT_EQ(back.overrides, std::vector<std::string>{"hidden=4,4"});
}

TEST(Executor, PoolRunsSideBySideAndIsolatesCrashes) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_exec");
  const fs::path script = root / "fake_train.sh";
  {
    std::ofstream(script) << kScript;
  }
  fs::permissions(script, fs::perms::owner_all);
  std::vector<rp::RunJob> jobs = {job(root, 0), job(root, 1), job(root, 2)};
  rp::LocalExecutor ex(script, 2);
  Silent obs;
  const auto out = ex.run_all(jobs, obs);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].status, "complete");
  EXPECT_EQ(out[1].status, "complete");
  EXPECT_EQ(out[2].status, "crashed");
  EXPECT_NE(out[2].message.find("exited with status 9"), std::string::npos) << out[2].message;
  EXPECT_NE(out[2].message.find("boom: simulated crash"), std::string::npos) << out[2].message;
  EXPECT_TRUE(fs::exists(jobs[2].dir / rp::kCrashFile));
  EXPECT_EQ(obs.started_count, 3);
  EXPECT_EQ(obs.finished_count, 3);
  // Jobs 0 and 1 ran at the same time: each started before the other ended.
  EXPECT_LT(read_ns(jobs[0].dir / "start"), read_ns(jobs[1].dir / "end"));
  EXPECT_LT(read_ns(jobs[1].dir / "start"), read_ns(jobs[0].dir / "end"));

  // The run index reads the same folders back, and the sample source leaves the crash out.
  rp::GridPlan plan;
  for (const auto& j : jobs) {
    rp::PlannedRun r;
    r.group = "g";
    r.algo = "random";
    r.env = "Pendulum-v1";
    r.seed = j.spec.seed;
    r.spec = j.spec;
    r.hash = j.dir.filename().string();
    r.dir = j.dir;
    plan.runs.push_back(r);
  }
  const rp::RunIndex index = rp::RunIndex::scan(plan);
  EXPECT_EQ(index.runs[0].status, "complete");
  EXPECT_EQ(index.runs[2].status, "crashed");
  rp::MetricSpec m;
  m.metric = "final_return";
  m.final_k = 1;
  const rp::GroupSample s = rp::samples_from_runs(index)("g", "Pendulum-v1", m);
  EXPECT_EQ(s.values, (std::vector<double>{0.0, 1.0}));  // the last evaluation of seeds 0 and 1
  ASSERT_EQ(s.excluded.size(), 1u);
  EXPECT_EQ(s.excluded[0].status, "crashed");
  fs::remove_all(root);
}

TEST(Executor, ARunLockedByAnotherProcessIsLeftAlone) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_lock");
  const fs::path script = root / "fake_train.sh";
  {
    std::ofstream(script) << kScript;
  }
  fs::permissions(script, fs::perms::owner_all);
  const rp::RunJob j = job(root, 0);
  fs::create_directories(j.dir);
  const int fd = ::open((j.dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  // flock locks belong to the open file description, so a second open in this process conflicts.
  rp::LocalExecutor ex(script, 1);
  Silent obs;
  const auto out = ex.run_all({j}, obs);
  EXPECT_EQ(out[0].status, "busy");
  EXPECT_FALSE(fs::exists(j.dir / "final.json"));
  ::close(fd);
  EXPECT_EQ(ex.run_all({j}, obs)[0].status, "complete");
  fs::remove_all(root);
}

TEST(Executor, ProgressEtaScalesEstimatesByMeasuredTime) {
  std::vector<rp::RunJob> jobs = {job("/r", 0), job("/r", 1), job("/r", 2)};
  for (auto& j : jobs) j.estimated_s = 10.0;
  std::ostringstream sink;
  rp::ConsoleProgress p(jobs, 1, 0, sink, 1e9);
  EXPECT_NEAR(p.eta_seconds(), 30.0, 1e-9);
  p.started(0);
  p.finished(0, {"complete", "", 20.0});  // took twice its estimate
  EXPECT_NEAR(p.eta_seconds(), 40.0, 1e-9);  // two runs left at 2 x 10 s
  EXPECT_NE(sink.str().find("1/3 runs done"), std::string::npos) << sink.str();
}

TEST(Executor, ProgressCountsARunStoppedWithItsCheckpointApartFromDoneAndFailed) {
  std::vector<rp::RunJob> jobs = {job("/r", 0), job("/r", 1), job("/r", 2)};
  for (auto& j : jobs) j.estimated_s = 10.0;
  std::ostringstream sink;
  rp::ConsoleProgress p(jobs, 1, 0, sink, 1e9);
  p.started(0);
  p.finished(0, {"complete", "", 10.0});
  p.started(1);
  p.finished(1, {"interrupted", "stopped on request after writing its checkpoint; rerun to resume it", 3.0});
  EXPECT_EQ(p.failures(), 0);
  EXPECT_EQ(p.interrupted(), 1);
  const std::string last = sink.str().substr(sink.str().rfind("[replicate] "));
  EXPECT_NE(last.find("1/3 runs done; 1 stopped with a checkpoint"), std::string::npos) << last;
  EXPECT_EQ(last.find("failed"), std::string::npos) << last;
  // The interrupted run's 3 s of a 10 s estimate do not shrink the ETA of the one left.
  EXPECT_NEAR(p.eta_seconds(), 10.0, 1e-9);
}

TEST(Engine, SourceDirectoryFromTheEnvironmentFirst) {
  const fs::path fake = rlrepro::testing::fresh_temp_dir("rlrepro_src");
  fs::create_directories(fake / "reference");
  std::ofstream(fake / "CMakeLists.txt") << "# not a real project\n";
  std::ofstream(fake / "reference" / "zeta.toml") << "";
  const char* old = std::getenv("RLREPRO_SOURCE_DIR");
  const std::string saved = old ? old : "";
  ::setenv("RLREPRO_SOURCE_DIR", fake.c_str(), 1);
  EXPECT_EQ(rp::locate_source_dir(), fs::weakly_canonical(fake));
  EXPECT_EQ(rp::list_papers(fake), std::vector<std::string>{"zeta"});
  EXPECT_EQ(rp::report_file(rp::default_paths(fake), "zeta", "smoke"), fake / "reports" / "smoke" / "zeta.md");
  EXPECT_EQ(rp::report_file(rp::default_paths(fake), "zeta", "short"), fake / "reports" / "zeta.md");
  // A folder without reference/ is not taken; the search goes on (and finds the real tree or fails).
  ::setenv("RLREPRO_SOURCE_DIR", "/nonexistent-rlrepro", 1);
  try {
    EXPECT_NE(rp::locate_source_dir(), fs::path("/nonexistent-rlrepro"));
  } catch (const rlrepro::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-rlrepro"), std::string::npos) << e.what();
  }
  if (old) ::setenv("RLREPRO_SOURCE_DIR", saved.c_str(), 1);
  else ::unsetenv("RLREPRO_SOURCE_DIR");
  fs::remove_all(fake);
}
