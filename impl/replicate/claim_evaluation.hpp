#pragma once
// Every claim of a paper against what was measured at one budget: per claim its rows (one per env,
// and per compared pair), the per-seed samples each row was decided on, effect sizes, intervals,
// raw and Holm-adjusted p-values, power, seeds needed and the verdict. The output is the
// results/<paper>/<budget>/claims.json document (its types: replicate/claims_document.hpp); every
// number in it can be recomputed from the samples it carries.
//
// Verdicts: replicate/verdict.hpp and reference/SCHEMA.md ("Verdicts"). Each decided row carries
// both directions' p-values (raw and Holm-adjusted over every tested row of the paper at this
// budget), the family size and its reason in words; each claim's reason names the rows that
// decided it. Implementation checks are counted apart from empirical claims.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replicate/claims_document.hpp"
#include "replicate/curve.hpp"
#include "replicate/reference.hpp"
#include "replicate/run_index.hpp"
#include "replicate/verdict.hpp"

namespace rlrepro::replicate {


// Which code made a run: config.json's build block, written by the binary that last started or
// resumed it. Run hashes leave the code version out on purpose (runs are reused across commits),
// so this is how claims.json and the report tell which commits their numbers come from.
struct RunOrigin {
  std::string hash;
  std::string commit;  // empty when the run has no readable config.json
  bool dirty = false;  // built from a tree with uncommitted changes
  std::string imported;  // a published curve's provenance (config.json "imported"); no commit made it
};

// The per-seed values of one group on one env, and the runs left out (with why).
struct GroupSample {
  std::vector<uint64_t> seeds;
  std::vector<double> values;
  std::vector<RunOrigin> origins;  // aligned with values; may be empty (synthetic samples)
  std::vector<ExcludedRun> excluded;
};
RunOrigin run_origin(const RunRecord& run);  // reads the run's config.json
// claims.json's "provenance": the analysing build, every (commit, dirty) that made the runs the
// samples came from with its number of runs (counted once per run folder), and warnings when they
// come from more than one commit, from a dirty tree, or from no recorded commit.
Provenance provenance_of(const std::vector<RunOrigin>& origins);

using SampleSource = std::function<GroupSample(const std::string& group, const std::string& env, const MetricSpec&)>;
SampleSource samples_from_runs(const RunIndex& runs);

// A check's JSON (checks::to_json) by name, or nullopt when no such check exists.
using CheckRunner = std::function<std::optional<nlohmann::json>(const std::string& name)>;

struct EvaluationContext {
  std::string budget;
  // A sequential budget (Budget::sequential): its comparison rows are decided by AdaStop over the
  // stages that were run (replicate/sequential_decision.hpp), the other rows by their fixed-sample
  // tests, with alpha split between the two (SCHEMA.md, "Sequential budgets"). nullptr: fixed.
  const Budget* sequential = nullptr;
  std::function<bool(const std::string& algo)> has_algo;
  SampleSource samples;
  CheckRunner checks;
};

ClaimsDocument evaluate_claims(const Reference& ref, const EvaluationContext& ctx);

}  // namespace rlrepro::replicate
