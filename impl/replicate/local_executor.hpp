#pragma once
// A local pool of `jobs` train processes (fork + exec of `program`, normally /proc/self/exe), each
// writing its output to <run>/train.log.
#include "replicate/executor.hpp"

namespace rlrepro::replicate {

class LocalExecutor : public Executor {
 public:
  LocalExecutor(std::filesystem::path program, int jobs);
  std::string name() const override { return "local"; }
  std::vector<JobOutcome> run_all(const std::vector<RunJob>& jobs, ExecutionObserver& observer) override;

 private:
  std::filesystem::path program_;
  int jobs_;
};

}  // namespace rlrepro::replicate
