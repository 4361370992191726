#include "execute/console_progress.hpp"

#include <algorithm>

#include "execute/cost_model.hpp"

namespace rlrepro::replicate {

ConsoleProgress::ConsoleProgress(const std::vector<RunJob>& jobs, int parallel, size_t already_complete,
                                 std::ostream& out, double interval_s)
    : jobs_(jobs),
      parallel_(std::max(1, parallel)),
      already_complete_(already_complete),
      out_(out),
      interval_s_(interval_s),
      start_(jobs.size()),
      t0_(clock::now()),
      last_summary_(clock::now()) {}

double ConsoleProgress::eta_seconds() const {
  const double scale = estimated_done_ > 0 ? measured_done_ / estimated_done_ : 1.0;
  double remaining = 0;
  for (size_t i = 0; i < jobs_.size(); ++i) {
    if (done_.count(i)) continue;
    double left = jobs_[i].estimated_s * scale;
    if (running_.count(i)) left -= std::chrono::duration<double>(clock::now() - start_[i]).count();
    remaining += std::max(0.0, left);
  }
  return remaining / std::min<double>(parallel_, std::max<size_t>(1, jobs_.size() - done_.size()));
}

void ConsoleProgress::started(size_t job) {
  start_[job] = clock::now();
  running_.insert(job);
  out_ << "[replicate] start " << jobs_[job].label << " (" << jobs_[job].dir.filename().string() << ", estimated "
       << format_duration(jobs_[job].estimated_s) << ")\n"
       << std::flush;
}

void ConsoleProgress::finished(size_t job, const JobOutcome& outcome) {
  running_.erase(job);
  done_.insert(job);  // it will not run again in this invocation, whatever its status
  if (outcome.status == "interrupted") {
    ++interrupted_;
  } else {
    estimated_done_ += jobs_[job].estimated_s;
    measured_done_ += outcome.wall_s;
    if (outcome.status != "complete") ++failures_;
  }
  out_ << "[replicate] " << outcome.status << " " << jobs_[job].label << " in " << format_duration(outcome.wall_s);
  if (!outcome.message.empty() && outcome.status != "complete") out_ << ": " << outcome.message;
  out_ << "\n";
  summary_line();
}

void ConsoleProgress::heartbeat() {
  if (std::chrono::duration<double>(clock::now() - last_summary_).count() >= interval_s_) summary_line();
}

void ConsoleProgress::summary_line() {
  last_summary_ = clock::now();
  const size_t total = jobs_.size() + already_complete_;
  out_ << "[replicate] " << done_.size() - interrupted_ + already_complete_ << "/" << total << " runs done";
  if (failures_) out_ << " (" << failures_ << " failed)";
  if (interrupted_) out_ << "; " << interrupted_ << " stopped with a checkpoint (a rerun resumes them)";
  if (!running_.empty()) {
    out_ << "; running:";
    for (size_t i : running_) out_ << " [" << jobs_[i].label << "]";
  }
  out_ << "; elapsed " << format_duration(std::chrono::duration<double>(clock::now() - t0_).count());
  if (done_.size() < jobs_.size()) out_ << ", ETA " << format_duration(eta_seconds());
  out_ << "\n" << std::flush;
}

}  // namespace rlrepro::replicate
