// The array's batch script, run by bash here the way slurmd runs it (SLURM_ARRAY_TASK_ID set), with
// a stand-in program that records the arguments it received: the shell itself is the independent
// check that quoting keeps every argument intact.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "replicate/slurm_script.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace rp = rlrepro::replicate;

namespace {

int run_shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Prints each argument on its own line between markers, into the task's stdout (train.log).
const char* kEcho = "#!/bin/sh\nfor a in \"$@\"; do printf '<%s>\\n' \"$a\"; done\n";

}  // namespace

TEST(SlurmScript, ShellQuoteSurvivesTheShell) {
  for (const std::string s : {"plain", "two words", "it's", "$HOME `id` $(id) \"q\" \\ ;|&*?", "", "'", "a\nb"}) {
    const fs::path out = rlrepro::testing::fresh_temp_dir("rlrepro_quote") / "out";
    ASSERT_EQ(run_shell("printf '%s' " + rp::shell_quote(s) + " > " + out.string()), 0) << s;
    EXPECT_EQ(rlrepro::read_file(out), s);
  }
}

TEST(SlurmScript, EachTaskRunsItsOwnCommandAndLogsToItsRunFolder) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_script");
  const fs::path prog = root / "echo_args.sh";
  std::ofstream(prog) << kEcho;
  fs::permissions(prog, fs::perms::owner_all);
  std::vector<rp::ArrayTask> tasks = {{root / "run a", {prog.string(), "train", "--out", (root / "run a").string()}},
                                      {root / "run'b", {prog.string(), "it's $HOME", "", "--resume"}}};
  const fs::path script = root / "array.sh";
  rlrepro::write_file_atomic(script, rp::array_script(tasks));
  ASSERT_EQ(run_shell("SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=1 bash " + script.string()), 0);
  const std::string log = rlrepro::read_file(root / "run'b" / "train.log");
  EXPECT_NE(log.find("[slurm] job 7_1 on "), std::string::npos) << log;
  EXPECT_NE(log.find(": starting"), std::string::npos) << log;
  EXPECT_NE(log.find("<it's $HOME>\n<>\n<--resume>\n"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(root / "run a" / "train.log"));  // task 0 did not run

  // With a checkpoint in the folder the log says the task resumes.
  fs::create_directories(root / "run a");
  std::ofstream(root / "run a" / "checkpoint.bin") << "x";
  ASSERT_EQ(run_shell("SLURM_ARRAY_JOB_ID=7 SLURM_ARRAY_TASK_ID=0 bash " + script.string()), 0);
  const std::string log0 = rlrepro::read_file(root / "run a" / "train.log");
  EXPECT_NE(log0.find("resuming from " + (root / "run a" / "checkpoint.bin").string()), std::string::npos) << log0;
  EXPECT_NE(log0.find("<train>\n<--out>\n<" + (root / "run a").string() + ">\n"), std::string::npos) << log0;

  // A task id outside the submission is an error, not a silent success.
  EXPECT_EQ(run_shell("SLURM_ARRAY_TASK_ID=2 bash " + script.string() + " 2>/dev/null"), 2);
  fs::remove_all(root);
}

TEST(SlurmScript, UnwritableRunFolderAndBusyRunGiveTheirExitCodes) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_script_err");
  const fs::path prog = root / "echo_args.sh";
  std::ofstream(prog) << kEcho;
  fs::permissions(prog, fs::perms::owner_all);
  // A regular file where a folder of the path should be: not creatable, even for root.
  std::ofstream(root / "file") << "x";
  const fs::path blocked = root / "file" / "run";
  std::vector<rp::ArrayTask> tasks = {{blocked, {prog.string()}}, {root / "run1", {prog.string(), "ran"}}};
  const fs::path script = root / "array.sh";
  rlrepro::write_file_atomic(script, rp::array_script(tasks));
  const fs::path err = root / "stderr";
  EXPECT_EQ(run_shell("SLURM_ARRAY_TASK_ID=0 bash " + script.string() + " 2>" + err.string()), rp::kNotWritableExit);
  EXPECT_NE(rlrepro::read_file(err).find("run directory " + blocked.string() + " is not writable from the Slurm job"),
            std::string::npos)
      << rlrepro::read_file(err);

  // The local executor's lock held by someone else: the task leaves the run alone.
  fs::create_directories(root / "run1");
  const int fd = ::open((root / "run1" / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(run_shell("SLURM_ARRAY_TASK_ID=1 bash " + script.string() + " 2>/dev/null"), rp::kBusyExit);
  EXPECT_FALSE(fs::exists(root / "run1" / "train.log"));
  ::close(fd);
  EXPECT_EQ(run_shell("SLURM_ARRAY_TASK_ID=1 bash " + script.string()), 0);
  EXPECT_NE(rlrepro::read_file(root / "run1" / "train.log").find("<ran>"), std::string::npos);
  fs::remove_all(root);
}

TEST(SlurmScript, SbatchArguments) {
  rp::SbatchOptions o;
  o.partition = "gpu";
  o.time = "1:00:00";
  o.mem = "2G";
  o.cpus_per_task = 2;
  o.max_parallel = 4;
  o.job_name = "rlrepro-spac-smoke";
  o.extra = {"--qos=low", "--account=x"};
  const auto a = rp::sbatch_arguments(o, 36, "/r/slurm-%A_%a.out", "/r/array.sh");
  const std::vector<std::string> expected = {"--parsable", "--array=0-35%4", "--job-name=rlrepro-spac-smoke",
                                             "--output=/r/slurm-%A_%a.out", "--cpus-per-task=2", "--partition=gpu",
                                             "--time=1:00:00", "--mem=2G", "--qos=low", "--account=x", "/r/array.sh"};
  EXPECT_EQ(a, expected);
  o = rp::SbatchOptions{};
  EXPECT_EQ(rp::sbatch_arguments(o, 1, "o", "s")[1], "--array=0-0");
  EXPECT_THROW(rp::sbatch_arguments(o, 0, "o", "s"), rlrepro::Error);
}

TEST(SlurmScript, SbatchJobId) {
  EXPECT_EQ(rp::parse_sbatch_job_id("123\n"), "123");
  EXPECT_EQ(rp::parse_sbatch_job_id("4567;cluster1\n"), "4567");
  EXPECT_THROW(rp::parse_sbatch_job_id("Submitted batch job 12\n"), rlrepro::Error);
  EXPECT_THROW(rp::parse_sbatch_job_id(""), rlrepro::Error);
}
