#include "execute/local_executor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <thread>

#include "core/error.hpp"
#include "core/stop_signal.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;

LocalExecutor::LocalExecutor(fs::path program, int jobs) : program_(std::move(program)), jobs_(jobs) {
  if (jobs_ < 1) fail("--jobs must be at least 1, got ", jobs_);
  if (!fs::exists(program_)) fail("executor: program ", program_.string(), " does not exist");
}

namespace {

// Everything the child needs is prepared before fork(); the child only redirects and execs.
struct Launch {
  std::vector<std::string> args;
  std::vector<char*> argv;
  std::string log;
};

pid_t spawn(const fs::path& program, Launch& l) {
  l.argv.clear();
  l.argv.push_back(const_cast<char*>(program.c_str()));
  for (auto& a : l.args) l.argv.push_back(a.data());
  l.argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) fail("executor: fork failed: ", std::strerror(errno));
  if (pid == 0) {
    const int fd = ::open(l.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execv(program.c_str(), l.argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

std::vector<JobOutcome> LocalExecutor::run_all(const std::vector<RunJob>& jobs, ExecutionObserver& observer) {
  using clock = std::chrono::steady_clock;
  std::vector<JobOutcome> outcomes(jobs.size());
  std::deque<size_t> pending;
  for (size_t i = 0; i < jobs.size(); ++i) pending.push_back(i);
  struct Running {
    size_t job;
    clock::time_point start;
    Launch launch;
    int lock_fd;
  };
  std::map<pid_t, Running> running;
  auto last_beat = clock::now();
  bool stopping = false;
  while (!pending.empty() || !running.empty()) {
    // A stop request (SIGTERM or Ctrl-C of replicate, when the CLI catches them): every running
    // child is asked to checkpoint and stop (SIGTERM), nothing new starts, and the loop waits for
    // the children, so a rerun resumes every run where it stopped.
    if (!stopping && stop_requested()) {
      stopping = true;
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
      for (size_t i : pending) outcomes[i] = {"interrupted", "not started: replicate was asked to stop", 0.0};
      pending.clear();
    }
    while (!pending.empty() && static_cast<int>(running.size()) < jobs_) {
      const size_t i = pending.front();
      pending.pop_front();
      fs::create_directories(jobs[i].dir);
      // Two replicate processes sharing a runs folder must not train the same spec at once; the
      // lock lives as long as this process waits for the run (close-on-exec: the child never holds it).
      const int lock_fd = ::open((jobs[i].dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (lock_fd < 0 || ::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
        if (lock_fd >= 0) ::close(lock_fd);
        observer.started(i);
        outcomes[i] = {"busy", "another rlrepro process is running this spec in the same folder", 0.0};
        observer.finished(i, outcomes[i]);
        continue;
      }
      try {
        write_spec_file(jobs[i]);
      } catch (const IoError& e) {
        ::close(lock_fd);
        observer.started(i);
        outcomes[i] = {"io-error", cat("could not write its spec file: ", e.what()), 0.0};
        observer.finished(i, outcomes[i]);
        continue;
      }
      Running r{i, clock::now(), {}, lock_fd};
      r.launch.args = train_arguments(jobs[i]);
      r.launch.log = (jobs[i].dir / "train.log").string();
      const pid_t pid = spawn(program_, r.launch);
      running.emplace(pid, std::move(r));
      observer.started(i);
    }
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, WNOHANG);
    if (done > 0) {
      const auto it = running.find(done);
      if (it == running.end()) continue;  // not one of ours
      const double wall = std::chrono::duration<double>(clock::now() - it->second.start).count();
      const size_t i = it->second.job;
      ::close(it->second.lock_fd);
      running.erase(it);
      try {
        outcomes[i] = collect_outcome(jobs[i], status, wall);
      } catch (const std::exception& e) {
        outcomes[i] = {"crashed", cat("could not read the run folder: ", e.what()), wall};
      }
      observer.finished(i, outcomes[i]);
      continue;
    }
    if (done < 0 && errno != EINTR && errno != ECHILD) fail("executor: waitpid failed: ", std::strerror(errno));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (clock::now() - last_beat > std::chrono::seconds(1)) {
      last_beat = clock::now();
      observer.heartbeat();
    }
  }
  return outcomes;
}

}  // namespace rlrepro::replicate
