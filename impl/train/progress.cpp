#include "train/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "core/error.hpp"

namespace rlrepro {

Progress::Progress(std::string label, int64_t total, int64_t start, ProgressMode mode, double interval_s)
    : label_(std::move(label)), total_(total), start_(start), mode_(mode), interval_s_(interval_s) {
  if (mode_ == ProgressMode::Auto) mode_ = ::isatty(2) ? ProgressMode::Live : ProgressMode::Lines;
  t0_ = last_print_ = std::chrono::steady_clock::now();
}

std::string Progress::line(int64_t step) const {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double rate = el > 0 ? (step - start_) / el : 0.0;
  const double eta = rate > 0 ? (total_ - step) / rate : 0.0;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %lld/%lld steps (%.0f%%), %.0f steps/s, ETA %.0fs, last eval %s",
                label_.c_str(), static_cast<long long>(step), static_cast<long long>(total_),
                total_ > 0 ? 100.0 * step / total_ : 100.0, rate, eta, last_eval_.c_str());
  return buf;
}

void Progress::tick(int64_t step) {
  if (mode_ == ProgressMode::Quiet || (step & 255) != 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (mode_ == ProgressMode::Live && since >= 0.5) {
    std::fprintf(stderr, "\r\033[K%s", line(step).c_str());
    last_print_ = now;
  } else if (mode_ == ProgressMode::Lines && since >= interval_s_) {
    std::fprintf(stderr, "%s\n", line(step).c_str());
    last_print_ = now;
  }
}

void Progress::evaluation(int64_t step, double mean, double std) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f +- %.2f", mean, std);
  last_eval_ = buf;
  if (mode_ == ProgressMode::Quiet) return;
  std::fprintf(stderr, "%s%s\n", mode_ == ProgressMode::Live ? "\r\033[K" : "", line(step).c_str());
  last_print_ = std::chrono::steady_clock::now();
}

void Progress::finish(const std::string& status, int64_t step) {
  if (mode_ == ProgressMode::Quiet) return;
  std::fprintf(stderr, "%s%s: %s at step %lld\n", mode_ == ProgressMode::Live ? "\r\033[K" : "", label_.c_str(),
               status.c_str(), static_cast<long long>(step));
}

}  // namespace rlrepro
