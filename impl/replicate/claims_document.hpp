#pragma once
// claims.json as types: the contract between `analyze`, which evaluates the claims into a
// ClaimsDocument (replicate/claim_evaluation.hpp) and writes it, and `report`, the index, the
// sequential driver and the calibration pool, which read it back. One definition of every field.
//
// - to_json gives the file's content; read_claims_document is the one reader. The reader is strict:
//   a missing or mistyped field is an error naming its path ("claims[3] (its id).rows[0].better:
//   missing field "n""), so a file written by an older rlrepro, or edited by hand, fails loudly
//   instead of reporting zeros.
// - std::optional fields are in the file exactly when set. Strings and lists noted "empty: absent"
//   are left out of the file when empty.
// - JSON has no NaN or infinity: a number that is not finite is written as null and read back as
//   NaN (power, p-values and Cohen's d are null whenever the test has none; boundaries before an
//   interim has one).
// - The row shapes: compare, count and ranking rows carry better/worse; equivalence rows first/second
//   with their margin; value and threshold rows one sample; sensitivity rows the stable and
//   sensitive groups. reference/SCHEMA.md describes the claim kinds that make them.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "replicate/reference.hpp"
#include "replicate/verdict.hpp"

namespace rlrepro::replicate {

// [low, high]; for an equivalence region a high of +inf is written as "inf".
struct Interval {
  double low = 0.0, high = 0.0;
};

// A run that gave no value to a sample, and why (status "missing": not run yet).
struct ExcludedRun {
  uint64_t seed = 0;
  std::string status, message;
};

// Which run a value came from and which commit made it (commit empty: none recorded; null in the file).
struct SampleOrigin {
  std::string run, commit;
  bool dirty = false;
};

// One group's per-seed values on one env: the sample a row was decided on, with its summaries.
struct Measurement {
  std::string group, algo, env;
  std::vector<uint64_t> seeds;
  std::vector<double> samples;  // aligned with seeds; "n" in the file is its size
  std::vector<ExcludedRun> excluded;
  std::optional<std::vector<SampleOrigin>> origins;
  std::optional<double> mean;                     // n >= 1
  std::optional<double> std;                      // n >= 2 (ddof 1)
  std::optional<Interval> ci95;                   // n >= 2: the t-interval of the mean
  std::optional<Interval> bootstrap_ci95;         // n >= 2 and std > 0: percentile bootstrap of the mean
};

// The observed effect of a row. Compare rows: mean_difference, in_claimed_direction,
// probability_of_improvement, and (unless both samples are constant) cohens_d and ci95. Equivalence
// rows: mean_difference, region, and ci_1m2alpha and ci95. Sensitivity rows: range_difference,
// ci95 (bootstrap) and resamples.
struct Effect {
  std::optional<double> mean_difference;
  std::optional<std::string> in_claimed_direction;
  std::optional<double> probability_of_improvement;
  std::optional<double> cohens_d;  // nullable
  std::optional<Interval> ci95;
  std::optional<Interval> region;
  std::optional<Interval> ci_1m2alpha;
  std::optional<double> range_difference;
  std::optional<int> resamples;
};

// Welch's statistics: t and df (compare rows); df, t_low, standard_error and for TOST t_high
// (equivalence rows).
struct WelchStatistics {
  std::optional<double> t, df, t_low, t_high, standard_error;
};

// Seeds per group that would reach the target power at the strictest Holm level alpha.
struct SeedsNeededRecord {
  bool reached = false;
  int seeds = 0;
  double alpha = 0.0, target_power = 0.0;
};

// A comparison row decided by AdaStop at a sequential budget (SCHEMA.md, "Sequential budgets").
struct AdaStopRecord {
  std::string decision;  // stats::adastop_decision_text
  int interim = 0, of = 0, seeds_per_group = 0;
  std::vector<uint64_t> seeds;
  double statistic = 0.0;
  double boundary = 0.0;  // nullable: no boundary yet
  double scale = 0.0, alpha = 0.0;
  int comparisons = 0;
  std::optional<int> expected_last_stage;  // open comparisons only
};

// The written rule that leaves a row out of this budget's tests.
struct ExclusionRecord {
  std::string rule, reason;
};

// One tested comparison of a claim: on one env, one pair (or the claim's group), with the test that
// decided it.
struct ClaimRow {
  std::string env, label, test;  // test: the claim's test, or "adastop" for a sequential row
  Verdict verdict = Verdict::inconclusive;
  std::string reason;
  std::optional<std::string> note, versus_env;
  std::optional<Measurement> better, worse;                   // compare, count, ranking
  std::optional<Measurement> first, second;                   // equivalence
  std::optional<Measurement> sample;                          // value, threshold
  std::optional<std::vector<Measurement>> stable, sensitive;  // sensitivity
  std::optional<double> value, tolerance;                     // value (tolerance: its equivalence test)
  std::optional<std::string> value_label;
  std::optional<double> bound;  // threshold
  std::optional<std::string> op;
  std::optional<double> margin;  // equivalence
  std::optional<std::string> margin_rule, power_method;
  std::optional<double> range_stable, range_sensitive;  // sensitivity
  std::optional<Effect> effect;
  std::optional<WelchStatistics> welch;
  std::optional<double> power;  // nullable: at the observed effect and spreads
  // Tested rows: both directions' raw p-values (nullable), their Holm adjustments and the family.
  std::optional<double> p, p_opposite, p_adjusted, p_opposite_adjusted;
  std::optional<int> family_size;
  std::optional<SeedsNeededRecord> seeds_needed, seeds_needed_opposite;
  std::optional<AdaStopRecord> adastop;
  std::optional<ExclusionRecord> excluded_by;

  // The sides that carry a measurement, in the order better, worse, sample, first, second.
  std::vector<const Measurement*> sides() const;
};

// An analytic check's outcome: checks::to_json's document, kept as it is (the file carries it
// unchanged), with the fields the report reads typed beside it.
struct CheckPartRecord {
  std::string what;
  nlohmann::json expected, measured;  // a check's values take many shapes (a number, {"min": lo}, a fact)
  double tolerance = 0.0;
  bool pass = false;
};
struct CheckRecord {
  nlohmann::json document;  // as checks::to_json wrote it
  std::string name;
  bool pass = false;
  std::vector<CheckPartRecord> parts;
};
CheckRecord read_check_record(const nlohmann::json& j);  // checks::to_json's document

// kind count: one env's outcome (win, loss, undecided) with its row counts.
struct EnvOutcome {
  std::string env, outcome;
  int rows = 0, reproduced = 0, opposite = 0;
};

enum class Evidence { empirical, check };

// One claim: how it was read from the reference file, and its outcome at this budget.
struct ClaimResult {
  std::string id, says, where;
  ClaimKind kind = ClaimKind::compare;
  std::vector<std::string> budgets, groups;
  std::string note, metric, column, test, require, check;  // empty: absent
  std::optional<std::pair<int64_t, int64_t>> window;
  std::optional<Direction> direction;
  std::vector<std::string> envs;  // empty: absent
  // "margin" in the file: a number, or a table by env.
  std::optional<double> margin;
  std::map<std::string, double> margin_per_env;
  std::optional<double> margin_rel;
  std::optional<int> at_least, at_most;
  std::optional<CheckRecord> check_result;
  std::optional<std::vector<EnvOutcome>> envs_outcome;
  Verdict verdict = Verdict::inconclusive;
  std::string reason;
  bool decidable = false;
  Evidence evidence = Evidence::empirical;
  std::vector<ClaimRow> rows;
};

// Which builds made the runs the samples came from, and which analysed them.
struct RunBuild {
  std::string commit;  // empty: none recorded (null in the file)
  bool dirty = false;
  int runs = 0;
};
struct ImportedSource {
  std::string source;
  int runs = 0;
};
struct Provenance {
  std::string analysis_commit;
  bool analysis_dirty = false;
  int runs = 0;
  std::vector<RunBuild> run_builds;
  std::vector<ImportedSource> imported;
  bool single_clean_commit = false;
  std::vector<std::string> warnings;
};

// rliable summaries (replicate/aggregate_summary.hpp) of one grid block.
struct IntervalEstimateRecord {
  double estimate = 0.0, low = 0.0, high = 0.0;
  int resamples = 0;
};
struct NormalizationAnchor {
  std::string task;
  double random = 0.0, best = 0.0;
};
struct GroupAggregate {
  std::string group, label;
  IntervalEstimateRecord iqm, mean;
  std::vector<double> tau, fraction, low, high;  // the performance profile
};
struct ImprovementProbability {
  std::string better, worse;
  IntervalEstimateRecord poi;
};
struct AggregateBlock {
  std::vector<std::string> groups, tasks, left_out;  // tasks: those used; left_out: with why
  std::string metric;
  std::string skipped;  // empty: absent. Non-empty: why no summary (then anchors, per_group and
                        // probability_of_improvement are absent)
  std::vector<NormalizationAnchor> anchors;
  std::vector<GroupAggregate> per_group;
  std::vector<ImprovementProbability> probability_of_improvement;
};

// A sequential budget's design and state (SCHEMA.md, "Sequential budgets").
struct ExpectedLastStage {
  std::string group, env;
  int stage = 0;
};
struct SequentialRecord {
  int n = 0, K = 0;
  std::string spending, boundary;
  int64_t permutations = 0;
  uint64_t seed = 0;
  size_t comparisons = 0, other_rows = 0;
  double alpha_comparisons = 0.0, alpha_other_rows = 0.0;
  int interims_run = 0, next_stage = 0;
  bool done = false;
  std::vector<double> boundaries;  // per interim; nullable entries
  double level_spent = 0.0;
  std::string waiting;
  std::vector<std::pair<std::string, std::string>> open_pairs;  // (group, env)
  std::vector<ExpectedLastStage> expected_last_stage;
};

// results/<paper>/<budget>/claims.json.
struct ClaimsDocument {
  std::string paper, title, budget;
  double alpha = 0.05, target_power = 0.8;
  int final_k = 0;
  int holm_family_size = 0, rows_tested = 0, rows_decided = 0;
  std::string commit;  // the analysing build
  bool dirty = false;
  std::optional<Provenance> provenance;  // absent in files written before provenance was recorded
  // Claims per verdict, empirical claims and implementation checks apart.
  std::map<Verdict, int> empirical, checks;
  std::vector<ClaimResult> claims;
  // [normalization] of the reference file: random-policy returns by env, and where they come from.
  std::optional<std::pair<std::map<std::string, double>, std::string>> normalization;
  std::optional<std::vector<AggregateBlock>> aggregates;
  std::optional<SequentialRecord> sequential;
  std::optional<double> alpha_other_rows;  // sequential budgets: the fixed-sample rows' alpha
};

nlohmann::json to_json(const Measurement& m);
nlohmann::json to_json(const ClaimRow& r);
nlohmann::json to_json(const ClaimResult& c);
nlohmann::json to_json(const Provenance& p);
nlohmann::json to_json(const AggregateBlock& a);
nlohmann::json to_json(const ClaimsDocument& d);

ClaimsDocument read_claims_document(const nlohmann::json& j);
ClaimsDocument load_claims_document(const std::filesystem::path& file);  // the error names the file

const char* evidence_text(Evidence e);

}  // namespace rlrepro::replicate
