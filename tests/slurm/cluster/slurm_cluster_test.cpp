// `rlrepro replicate --executor slurm` against a real single-node Slurm (tests/slurm/start_slurm.sh):
// the smoke budget of a paper gives the same curves as the local executor; a task cancelled with
// scancel after its checkpoint resumes when the command is run again, ending with the curve of an
// uninterrupted run; and the errors for a missing sbatch, an unknown partition, a run folder that
// cannot be written (before submission, and from inside the job), and a failed task.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "replicate/reference.hpp"
#include "replicate/run_grid.hpp"

namespace fs = std::filesystem;
namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

int run(const std::string& cmd, std::string& output) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool wait_for(const std::function<bool()>& done, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

// The cluster: the ctest fixture's (status "up"), or one this process starts and stops itself.
class SlurmCluster : public ::testing::Environment {
 public:
  static inline std::string unavailable;  // why the tests skip; empty when the cluster is up

  void SetUp() override {
    const fs::path scratch = RLREPRO_SLURM_SCRATCH;
    ::setenv("SLURM_CONF", (scratch / "slurm.conf").c_str(), 1);
    std::string out;
    const std::string status = first_line(scratch / "status");
    if (status == "up" && run("sinfo -h -o %T", out) == 0 && out.find("idle") != std::string::npos) return;
    if (status.rfind("unavailable: ", 0) == 0) {
      unavailable = status.substr(13);
      return;
    }
    const int rc = run(std::string(RLREPRO_SLURM_SCRIPTS) + "/start_slurm.sh " + scratch.string(), out);
    owned_ = true;
    const std::string now = first_line(scratch / "status");
    if (rc != 0 || now != "up") unavailable = now.rfind("unavailable: ", 0) == 0 ? now.substr(13) : "start_slurm.sh: " + out;
  }
  void TearDown() override {
    std::string out;
    if (owned_) run(std::string(RLREPRO_SLURM_SCRIPTS) + "/stop_slurm.sh " + RLREPRO_SLURM_SCRATCH, out);
  }

 private:
  static std::string first_line(const fs::path& p) {
    const std::string s = slurp(p);
    return s.substr(0, s.find('\n'));
  }
  bool owned_ = false;
};
[[maybe_unused]] auto* const cluster_env = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

#define REQUIRE_SLURM()                                                                                   \
  if (!SlurmCluster::unavailable.empty()) GTEST_SKIP() << "no Slurm here: " << SlurmCluster::unavailable; \
  else (void)0

const std::string kBin = RLREPRO_TEST_BINARY;

struct Dirs {
  fs::path root;
  std::string args() const {
    return " --runs-dir " + (root / "runs").string() + " --results-dir " + (root / "results").string() +
           " --reports-dir " + (root / "reports").string();
  }
};

fs::path temp_root(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rlrepro_slurm_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A source tree of its own with one small paper ("tiny": SAC on Pendulum, seeds and steps as
// asked), pointed to by RLREPRO_SOURCE_DIR, so a test controls how long its runs take.
struct TinyPaper {
  fs::path source;
  std::string env() const { return "RLREPRO_SOURCE_DIR=" + source.string() + " "; }
  rp::GridPlan plan(const fs::path& runs) const {
    return rp::expand_grid(rp::load_reference(source / "reference" / "tiny.toml"), "smoke", runs);
  }
};

TinyPaper tiny_paper(const fs::path& root, int seeds, int steps, int eval_every, int checkpoint_every) {
  TinyPaper t{root / "source"};
  fs::create_directories(t.source / "reference");
  std::ofstream(t.source / "CMakeLists.txt") << "# a stand-in source tree for the Slurm tests\n";
  std::ofstream(t.source / "reference" / "tiny.toml")
      << "[paper]\nid = \"tiny\"\ntitle = \"A tiny grid for the Slurm executor's tests\"\nseed_file = \"none.txt\"\n\n"
         "[[group]]\nname = \"sac\"\nalgo = \"sac-v1\"\n"
         "set = { hidden = [16, 16], start_steps = 100, batch_size = 32 }\n"
         "source = { hidden = \"test\", start_steps = \"test\", batch_size = \"test\" }\n\n"
         "[budget.smoke]\nseeds = "
      << seeds << "\nsteps = " << steps << "\neval_every = " << eval_every << "\neval_episodes = 1\ncheckpoint_every = "
      << checkpoint_every
      << "\n\n[[budget.smoke.grid]]\ngroups = [\"sac\"]\nenvs = [\"Pendulum-v1\"]\n\n"
         "[[claim]]\nid = \"tiny-learns\"\nsays = \"SAC gets above -2000 on Pendulum.\"\nwhere = \"nowhere\"\n"
         "kind = \"threshold\"\ngroup = \"sac\"\nenvs = [\"Pendulum-v1\"]\nmetric = \"final_return\"\nop = \">\"\n"
         "bound = -2000.0\nbudgets = [\"smoke\"]\n";
  return t;
}

std::string array_job_of(const fs::path& results, const std::string& paper, const std::string& budget, size_t i = 0) {
  const json j = json::parse(slurp(results / paper / budget / "slurm" / "submissions.json"));
  return j.at("submissions").at(i).at("job_id");
}

std::string job_state(const std::string& job) {
  std::string out;
  run("scontrol show job -o " + job, out);
  const size_t at = out.find("JobState=");
  return at == std::string::npos ? "" : out.substr(at + 9, out.find(' ', at) - at - 9);
}

}  // namespace

TEST(SlurmExecutor, SmokeBudgetGivesTheLocalExecutorsCurvesBitForBit) {
  REQUIRE_SLURM();
  const fs::path root = temp_root("smoke");
  const Dirs local{root / "local"}, slurm{root / "slurm"};
  std::string out;
  ASSERT_EQ(run(kBin + " replicate --paper spac --budget smoke --jobs 2 --no-figures" + local.args(), out), 0) << out;
  ASSERT_EQ(run(kBin + " replicate --paper spac --budget smoke --executor slurm --max-parallel 2 --poll-interval 0.5 "
                       "--no-figures" + slurm.args(), out),
            0)
      << out;
  EXPECT_NE(out.find("[slurm] submitted job"), std::string::npos) << out;
  EXPECT_NE(out.find(" pending, "), std::string::npos) << out;
  EXPECT_NE(out.find("ETA"), std::string::npos) << out;
  EXPECT_NE(out.find("[analyze] spac at smoke"), std::string::npos) << out;
  const json subs = json::parse(slurp(slurm.root / "results" / "spac" / "smoke" / "slurm" / "submissions.json"));
  ASSERT_EQ(subs["submissions"].size(), 1u);
  const auto& args = subs["submissions"][0]["sbatch_args"];
  const size_t n_tasks = subs["submissions"][0]["tasks"].size();
  EXPECT_EQ(args[1], "--array=0-" + std::to_string(n_tasks - 1) + "%2");  // one array, at most 2 at once

  size_t compared = 0;
  for (const auto& e : fs::directory_iterator(local.root / "runs" / "spac")) {
    const fs::path other = slurm.root / "runs" / "spac" / e.path().filename();
    ASSERT_TRUE(fs::exists(other / "curve.csv")) << other;
    EXPECT_EQ(json::parse(slurp(other / "final.json"))["status"], "complete") << other;
    EXPECT_EQ(slurp(e.path() / "curve.csv"), slurp(other / "curve.csv")) << e.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, n_tasks);
  EXPECT_EQ(std::distance(fs::directory_iterator(slurm.root / "runs" / "spac"), fs::directory_iterator{}),
            static_cast<long>(compared));
  const json exec = json::parse(slurp(slurm.root / "results" / "spac" / "smoke" / "execution.json"));
  EXPECT_EQ(exec["executor"], "slurm");
  EXPECT_TRUE(fs::exists(slurm.root / "results" / "spac" / "smoke" / "claims.json"));
  EXPECT_TRUE(fs::exists(slurm.root / "reports" / "smoke" / "spac.md"));

  // Run again: every run has final.json, so nothing is submitted and the analysis follows.
  ASSERT_EQ(run(kBin + " replicate --paper spac --budget smoke --executor slurm --no-figures" + slurm.args(), out), 0)
      << out;
  EXPECT_NE(out.find("running 0 with the slurm executor"), std::string::npos) << out;
  EXPECT_EQ(json::parse(slurp(slurm.root / "results" / "spac" / "smoke" / "slurm" / "submissions.json"))["submissions"].size(),
            1u);
  fs::remove_all(root);
}

TEST(SlurmExecutor, ACancelledTaskResumesFromItsCheckpointWhenTheCommandIsRerun) {
  REQUIRE_SLURM();
  const fs::path root = temp_root("cancel");
  const TinyPaper paper = tiny_paper(root, 1, 100000, 20000, 5000);
  const Dirs reference{root / "uninterrupted"}, slurm{root / "slurm"};
  const std::string cmd = paper.env() + kBin + " replicate --paper tiny --budget smoke --no-figures";
  std::string out;
  ASSERT_EQ(run(cmd + " --executor local --jobs 1" + reference.args(), out), 0) << out;

  ASSERT_EQ(run(cmd + " --executor slurm --detach" + slurm.args(), out), 0) << out;
  EXPECT_NE(out.find("runs submitted; no analysis"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(slurm.root / "results" / "tiny" / "smoke" / "claims.json"));
  const std::string job = array_job_of(slurm.root / "results", "tiny", "smoke");
  const fs::path dir = paper.plan(slurm.root / "runs").runs.at(0).dir;
  ASSERT_TRUE(wait_for([&] { return fs::exists(dir / "checkpoint.bin"); }, 180)) << "no checkpoint; job " << job_state(job);
  ASSERT_EQ(run("scancel " + job, out), 0) << out;
  ASSERT_TRUE(wait_for([&] { return job_state(job) == "CANCELLED"; }, 60)) << job_state(job);
  ASSERT_FALSE(fs::exists(dir / "final.json")) << "the run finished before it was cancelled; give it more steps";

  ASSERT_EQ(run(cmd + " --status" + slurm.args(), out), 0) << out;
  EXPECT_NE(out.find("CANCELLED"), std::string::npos) << out;
  EXPECT_NE(out.find("resumes from its checkpoint when rerun"), std::string::npos) << out;
  EXPECT_NE(out.find("0 pending, 0 running, 0 done, 1 failed"), std::string::npos) << out;

  ASSERT_EQ(run(cmd + " --executor slurm --poll-interval 0.5" + slurm.args(), out), 0) << out;
  EXPECT_NE(out.find("[slurm] submitted job"), std::string::npos) << out;
  EXPECT_EQ(json::parse(slurp(dir / "final.json"))["status"], "complete");
  EXPECT_NE(slurp(dir / "train.log").find("resuming from " + (dir / "checkpoint.bin").string()), std::string::npos)
      << slurp(dir / "train.log");
  const fs::path ref_dir = paper.plan(reference.root / "runs").runs.at(0).dir;
  EXPECT_EQ(slurp(dir / "curve.csv"), slurp(ref_dir / "curve.csv"));
  EXPECT_TRUE(fs::exists(slurm.root / "results" / "tiny" / "smoke" / "claims.json"));
  ASSERT_EQ(run(cmd + " --status" + slurm.args(), out), 0) << out;
  EXPECT_NE(out.find("0 pending, 0 running, 1 done, 0 failed"), std::string::npos) << out;
  fs::remove_all(root);
}

TEST(SlurmExecutor, AFailedTaskIsReportedWithExitCodeAndLogAndTheOthersFinish) {
  REQUIRE_SLURM();
  const fs::path root = temp_root("failed");
  const TinyPaper paper = tiny_paper(root, 2, 200, 100, 0);
  const Dirs d{root};
  // Run 1's folder holds another spec's run: its train process refuses it and exits 1.
  const fs::path bad = paper.plan(d.root / "runs").runs.at(1).dir;
  fs::create_directories(bad);
  rlrepro::write_file_atomic(bad / "config.json", R"({"spec": {"algo": "another"}})");
  std::string out;
  // With every resource option, so the real sbatch is seen to accept what the executor passes on.
  ASSERT_EQ(run(paper.env() + kBin + " replicate --paper tiny --budget smoke --executor slurm --poll-interval 0.5 "
                                      "--partition debug --time 0:10:00 --mem 200M --cpus-per-task 1 "
                                      "--sbatch-arg=--comment=rlrepro-test --no-figures" + d.args(), out),
            0)
      << out;
  const std::string job = array_job_of(d.root / "results", "tiny", "smoke");
  const json args = json::parse(slurp(d.root / "results" / "tiny" / "smoke" / "slurm" / "submissions.json"))
                        ["submissions"][0]["sbatch_args"];
  for (const char* a : {"--array=0-1", "--partition=debug", "--time=0:10:00", "--mem=200M", "--cpus-per-task=1",
                        "--comment=rlrepro-test"})
    EXPECT_NE(std::find(args.begin(), args.end(), a), args.end()) << a << " in " << args.dump();
  EXPECT_NE(out.find("exited with status 1 without final.json"), std::string::npos) << out;
  EXPECT_NE(out.find("holds a run of a different spec"), std::string::npos) << out;
  EXPECT_NE(out.find("[Slurm task " + job + "_1: FAILED, exit code 1:0; log " + (bad / "train.log").string()),
            std::string::npos)
      << out;
  EXPECT_EQ(json::parse(slurp(paper.plan(d.root / "runs").runs.at(0).dir / "final.json"))["status"], "complete");
  EXPECT_NE(out.find("1 runs did not complete"), std::string::npos) << out;
  fs::remove_all(root);
}

TEST(SlurmExecutor, ClearErrorsBeforeSubmission) {
  const fs::path root = temp_root("errors");
  const TinyPaper paper = tiny_paper(root, 1, 200, 100, 0);
  const Dirs d{root};
  const std::string cmd = paper.env() + kBin + " replicate --paper tiny --budget smoke --no-figures --executor slurm";
  std::string out;
  // No sbatch on PATH (this case needs no cluster).
  EXPECT_NE(run("PATH=/nonexistent-dir " + cmd + d.args(), out), 0) << out;
  EXPECT_NE(out.find("rlrepro: error: --executor slurm needs sbatch on PATH (searched /nonexistent-dir)"),
            std::string::npos)
      << out;
  REQUIRE_SLURM();
  EXPECT_NE(run(cmd + " --partition nosuch" + d.args(), out), 0) << out;
  EXPECT_NE(out.find("rlrepro: error: --partition nosuch does not exist on this cluster (partitions: debug"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(d.root / "results" / "tiny" / "smoke" / "slurm" / "submissions.json"));
  // A runs folder under a regular file cannot be created, not even by root.
  std::ofstream(root / "file") << "x";
  const std::string blocked = " --runs-dir " + (root / "file" / "runs").string() + " --results-dir " +
                              (root / "results").string() + " --reports-dir " + (root / "reports").string();
  EXPECT_NE(run(cmd + blocked, out), 0) << out;
  EXPECT_NE(out.find("rlrepro: error: run directory " + (root / "file" / "runs").string()), std::string::npos) << out;
  EXPECT_NE(out.find("is not writable"), std::string::npos) << out;
  fs::remove_all(root);
}

TEST(SlurmExecutor, ARunFolderThatTheJobCannotWriteIsAClearError) {
  REQUIRE_SLURM();
  const fs::path root = temp_root("jobwrite");
  const TinyPaper paper = tiny_paper(root, 1, 200, 100, 0);
  const Dirs d{root};
  // Submitted held, so the run folder can be made unwritable (a file in its place) between the
  // check before submission and the moment the job starts.
  const std::string cmd = paper.env() + kBin +
                          " replicate --paper tiny --budget smoke --no-figures --executor slurm --poll-interval 0.5 "
                          "--sbatch-arg=--hold" + d.args();
  ASSERT_EQ(std::system(("(" + cmd + " > " + (root / "out").string() + " 2>&1; echo $? > " + (root / "rc").string() +
                         ") &")
                            .c_str()),
            0);
  const fs::path record = d.root / "results" / "tiny" / "smoke" / "slurm" / "submissions.json";
  ASSERT_TRUE(wait_for([&] { return fs::exists(record) || fs::exists(root / "rc"); }, 60)) << slurp(root / "out");
  ASSERT_TRUE(fs::exists(record)) << slurp(root / "out");
  const std::string job = array_job_of(d.root / "results", "tiny", "smoke");
  const fs::path dir = paper.plan(d.root / "runs").runs.at(0).dir;
  fs::remove_all(dir);
  std::ofstream(dir) << "not a folder";
  std::string out;
  ASSERT_EQ(run("scontrol release " + job, out), 0) << out;
  ASSERT_TRUE(wait_for([&] { return fs::exists(root / "rc") && !slurp(root / "rc").empty(); }, 120))
      << slurp(root / "out");
  EXPECT_NE(std::stoi(slurp(root / "rc")), 0);
  const std::string said = slurp(root / "out");
  EXPECT_NE(said.find("rlrepro: error: run directory " + dir.string() + " is not writable from the Slurm job (task " +
                      job + "_0"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("the job said: rlrepro: run directory " + dir.string() + " is not writable from the Slurm job on "),
            std::string::npos)
      << said;
  fs::remove_all(root);
}
