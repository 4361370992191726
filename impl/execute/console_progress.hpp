#pragma once
// Progress of a grid on a terminal or a log: a line when a run starts or ends, and every
// `interval_s` a summary with runs done/total, the runs in flight and an ETA. The ETA scales the
// cost model's estimates by the ratio of measured to estimated time of the runs finished so far.
// A run stopped on request ("interrupted": its checkpoint is written, a rerun resumes it) is
// neither done nor failed, and its partial time does not enter the ETA's ratio; the summary counts
// it apart.
#include <chrono>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "execute/executor.hpp"

namespace rlrepro::replicate {

class ConsoleProgress : public ExecutionObserver {
 public:
  ConsoleProgress(const std::vector<RunJob>& jobs, int parallel, size_t already_complete, std::ostream& out,
                  double interval_s = 30.0);
  void started(size_t job) override;
  void finished(size_t job, const JobOutcome& outcome) override;
  void heartbeat() override;

  double eta_seconds() const;
  int failures() const { return failures_; }
  int interrupted() const { return interrupted_; }

 private:
  void summary_line();
  using clock = std::chrono::steady_clock;
  const std::vector<RunJob>& jobs_;
  int parallel_;
  size_t already_complete_;
  std::ostream& out_;
  double interval_s_;
  std::set<size_t> running_, done_;
  std::vector<clock::time_point> start_;
  double estimated_done_ = 0.0, measured_done_ = 0.0;
  int failures_ = 0, interrupted_ = 0;
  clock::time_point t0_, last_summary_;
};

}  // namespace rlrepro::replicate
