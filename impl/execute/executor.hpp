#pragma once
// Executors run train specs; the engine only hands them jobs and hears back outcomes. Every job is
// the single-run entry point `rlrepro train --spec DIR/spec.json --out DIR --resume --quiet`
// (write_spec_file, train_arguments), so a local
// process pool and a cluster executor (Slurm: one array task per job) run exactly the same thing,
// a crash takes down only its own run, and an interrupted run continues from its checkpoint.
#include <filesystem>
#include <string>
#include <vector>

#include "train/trainer.hpp"

namespace rlrepro::replicate {

// The executor's note in a run folder when the train process died without writing final.json.
inline constexpr const char* kCrashFile = "crash.json";

struct RunJob {
  std::string label;  // "sac on Hopper-v4 seed 3"
  TrainSpec spec;
  std::filesystem::path dir;
  double estimated_s = 0.0;
};

struct JobOutcome {
  // complete | diverged | failed (final.json) | crashed (no final.json) | busy (locked) |
  // submitted (handed to a batch system that runs it later: a detached Slurm submission) |
  // interrupted (stopped on request after its checkpoint, or never started because of one) |
  // io-error (its files could not be written; the last good checkpoint is kept) |
  // unrunnable (the batch system would never start it, e.g. a launch failure held it)
  std::string status;
  std::string message;
  double wall_s = 0.0;  // wall clock of this attempt
};

// The job's spec as one JSON file in its run folder (TrainSpec::to_json, the fields that config.json
// records and the run's hash covers); written before every launch, so a child process and a
// Slurm task read exactly the spec the engine planned and no field is spelt out twice.
inline constexpr const char* kSpecFile = "spec.json";
std::filesystem::path spec_file_of(const RunJob& job);
void write_spec_file(const RunJob& job);
// Arguments after the program name: train --spec DIR/spec.json --out DIR --resume --quiet.
std::vector<std::string> train_arguments(const RunJob& job);

class ExecutionObserver {
 public:
  virtual ~ExecutionObserver() = default;
  virtual void started(size_t job) = 0;
  virtual void finished(size_t job, const JobOutcome& outcome) = 0;
  virtual void heartbeat() {}  // called about once a second while jobs run
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::string name() const = 0;
  // How many of `pending` jobs run side by side (for the plan's estimate and the ETA).
  virtual int parallel_slots(size_t pending) const = 0;
  // Runs every job (each to completion, failure or crash) and returns one outcome per job.
  virtual std::vector<JobOutcome> run_all(const std::vector<RunJob>& jobs, ExecutionObserver& observer) = 0;
};

// Reads a finished attempt's folder: final.json's status, or "crashed" (and writes crash.json with
// the exit status and the tail of train.log) when the process left none.
JobOutcome collect_outcome(const RunJob& job, int wait_status, double wall_s);

}  // namespace rlrepro::replicate
