#pragma once
// Progress of a long run on stderr: a live line on a terminal, periodic plain lines otherwise
// (logs of batch jobs), and always one line per evaluation.
#include <chrono>
#include <cstdint>
#include <string>

#include "train/trainer.hpp"

namespace rlrepro {

class Progress {
 public:
  Progress(std::string label, int64_t total_steps, int64_t start_step, ProgressMode mode, double interval_s);
  void tick(int64_t step);                                  // cheap; prints when due
  void evaluation(int64_t step, double mean, double std);   // always printed (unless quiet)
  void finish(const std::string& status, int64_t step);

 private:
  std::string line(int64_t step) const;
  std::string label_;
  int64_t total_, start_;
  ProgressMode mode_;
  double interval_s_;
  std::chrono::steady_clock::time_point t0_, last_print_;
  std::string last_eval_ = "-";
};

}  // namespace rlrepro
