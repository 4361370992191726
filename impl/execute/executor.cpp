#include "execute/executor.hpp"

#include <sys/wait.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {
std::string tail_of(const fs::path& file, size_t bytes) {
  try {
    const std::string s = read_file(file);
    return s.size() > bytes ? s.substr(s.size() - bytes) : s;
  } catch (const Error&) {
    return "";
  }
}
}  // namespace

fs::path spec_file_of(const RunJob& job) { return job.dir / kSpecFile; }

void write_spec_file(const RunJob& job) {
  fs::create_directories(job.dir);
  write_file_atomic(spec_file_of(job), job.spec.to_json().dump(2) + "\n");
}

std::vector<std::string> train_arguments(const RunJob& job) {
  return {"train", "--spec", spec_file_of(job).string(), "--out", job.dir.string(), "--resume", "--quiet"};
}

JobOutcome collect_outcome(const RunJob& job, int wait_status, double wall_s) {
  JobOutcome out;
  out.wall_s = wall_s;
  const fs::path final_path = job.dir / "final.json";
  if (fs::exists(final_path)) {
    try {
      const json f = json::parse(read_file(final_path));
      out.status = f.value("status", "failed");
      out.message = f.value("message", "");
      return out;
    } catch (const json::exception& e) {
      out.status = "crashed";
      out.message = cat("unreadable final.json: ", e.what());
    }
  } else if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == kInterruptedExit) {
    out.status = "interrupted";
    out.message = "stopped on request after writing its checkpoint; rerun to resume it";
    return out;
  } else {
    out.status = "crashed";
    if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == kIoErrorExit) {
      out.status = "io-error";
      out.message = "could not write its files (its last good checkpoint is kept; rerun to resume)";
    } else if (WIFSIGNALED(wait_status)) out.message = cat("killed by signal ", WTERMSIG(wait_status));
    else if (WIFEXITED(wait_status)) out.message = cat("exited with status ", WEXITSTATUS(wait_status), " without final.json");
    else out.message = "ended without final.json";
  }
  const std::string log = tail_of(job.dir / "train.log", 2000);
  json crash = {{"message", out.message}, {"log_tail", log}, {"wall_s", wall_s}};
  fs::create_directories(job.dir);
  write_file_atomic(job.dir / kCrashFile, crash.dump(2) + "\n");
  if (!log.empty()) {
    // The last line of the log usually says what went wrong (an Error's message).
    size_t end = log.find_last_not_of('\n');
    if (end != std::string::npos) {
      const size_t start = log.rfind('\n', end);
      out.message += ": " + log.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
    }
  }
  return out;
}

}  // namespace rlrepro::replicate
