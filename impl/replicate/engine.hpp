#pragma once
// The replication pipeline of one paper at one budget (ARCHITECTURE.md, "data flow"):
//   replicate: reference/<id>.toml -> grid of run specs -> executor (runs without final.json)
//   analyze:   runs + analytic checks -> results/<id>/<budget>/{claims,runs,curves}.json
//   report:    results -> reports/<id>.md (+ figures), reports/README.md (index)
// Smoke reports go to reports/smoke/ so that CI never overwrites a checked-in report.
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replicate/claim_evaluation.hpp"
#include "execute/executor.hpp"
#include "replicate/reference.hpp"
#include "replicate/run_grid.hpp"

namespace rlrepro::replicate {

struct EnginePaths {
  std::filesystem::path source;   // the source tree (holds reference/ and reports/scripts/)
  std::filesystem::path runs;     // runs/<paper>/<hash>/
  std::filesystem::path results;  // results/<paper>/<budget>/
  std::filesystem::path reports;  // reports/<paper>.md, reports/figures/<paper>/
};

// RLREPRO_SOURCE_DIR, else the binary's ../.. (build/bin/rlrepro), else the working directory and
// its parents: the first that holds reference/. Error naming every place tried.
std::filesystem::path locate_source_dir();
EnginePaths default_paths(const std::filesystem::path& source);

std::vector<std::string> list_papers(const std::filesystem::path& source);  // ids of reference/*.toml
Reference load_paper(const EnginePaths& paths, const std::string& paper);   // Error listing the papers
std::filesystem::path results_dir(const EnginePaths& paths, const std::string& paper, const std::string& budget);
std::filesystem::path report_file(const EnginePaths& paths, const std::string& paper, const std::string& budget);

std::vector<RunJob> jobs_for(const GridPlan& plan, const class CostModel& cost);
// The runs a budget has on disk, as analyze reads them: a fixed budget's grid, or a sequential
// budget's stages replayed from its runs (what `rlrepro archive` copies).
GridPlan plan_on_disk(const EnginePaths& paths, const Reference& ref, const std::string& budget);
// The grid, what it will cost and what it skips, as printed by --dry-run (and before a real run).
// "40 runs, about 1h 17m of single-core compute (38m on 2 cores)": a budget's cost in one line.
std::string budget_cost_line(const Reference& ref, const std::string& budget, const EnginePaths& paths);
std::string describe_plan(const Reference& ref, const GridPlan& plan, const CostModel& cost, int jobs);

struct ReplicateOptions {
  std::string paper;
  std::string budget = "short";
  int jobs = 1;
  bool dry_run = false;
  bool report = true;
  bool figures = true;
};

// Returns the exit status of `rlrepro replicate`: 0 when every run has final.json (failed and
// diverged runs are results), 1 when some have none after this attempt (crashed, io-error,
// unrunnable, busy: a rerun retries them), kInterruptedExit after a stop request. `executor` may be
// null for a dry run.
int replicate(const EnginePaths& paths, const ReplicateOptions& options, Executor* executor, const CheckRunner& checks,
              std::ostream& out);

// Writes claims.json, runs.json and curves.json; returns claims.json's document. The overloads
// with a Reference take the paper already loaded (replicate loads it once for all three steps).
ClaimsDocument analyze(const EnginePaths& paths, const std::string& paper, const std::string& budget,
                       const CheckRunner& checks, std::ostream& out);
ClaimsDocument analyze(const EnginePaths& paths, const Reference& ref, const std::string& budget,
                       const CheckRunner& checks, std::ostream& out);

// Writes the report (and figures when asked and /usr/bin/python3 can draw them) and the index.
std::filesystem::path report(const EnginePaths& paths, const std::string& paper, const std::string& budget,
                             bool figures, std::ostream& out);
std::filesystem::path report(const EnginePaths& paths, const Reference& ref, const std::string& budget, bool figures,
                             std::ostream& out);

}  // namespace rlrepro::replicate
