#pragma once
// A paper's reference file (reference/<id>.toml, schema in reference/SCHEMA.md): its claims, its
// own numbers, context numbers from the field, the named algorithm configurations ("groups") and
// the run grid of each budget. The loader checks everything it can before a single run starts and
// names file, line and key in every error.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rlrepro::replicate {

// One `--set key=value` with where the value comes from.
struct Setting {
  std::string key;
  std::string value;   // as typed after --set (lists "256,256")
  std::string source;  // paper section, source code, or why (budget overrides)
};

struct Group {
  std::string name;
  std::string algo;
  std::string label;  // legend text
  std::vector<Setting> settings;
  // A group of published results instead of our training (e.g. a fidelity source): per env the
  // curve file (relative to the reference file's folder, the format of reference/fidelity/README.md)
  // whose seed columns become this group's runs; never trained. `provenance` names where the
  // numbers come from (repository, path, commit).
  std::map<std::string, std::string> imported;
  std::string provenance;
  // An external program instead of one of ours (algo "external"): its command template
  // (train/external_program.hpp, replications/EXTERNAL.md).
  std::string command;
  bool is_imported() const { return !imported.empty(); }
  int line = 0;
};

struct GridBlock {
  std::vector<std::string> groups;
  std::vector<std::string> envs;
  std::vector<uint64_t> seeds;
  int64_t steps = 0;
  int64_t eval_every = 0;
  int eval_episodes = 0;
  int64_t checkpoint_every = 0;
  std::map<std::string, double> env_options;
  int line = 0;
};

struct BudgetOverride {
  std::vector<std::string> groups;
  std::vector<Setting> settings;  // each carries the override's `source`
  int line = 0;
};

// A sequential budget's design (SCHEMA.md, "Sequential budgets"): stages of n seeds per group, at
// most K; the comparison rows are decided by AdaStop (impl/stats/adastop.hpp) over the whole
// paper's comparisons, the other rows by their fixed-sample tests on the seeds that were run.
struct SequentialDesign {
  int n = 5, K = 3;
  std::string spending = "obrien-fleming";  // linear | obrien-fleming
  int64_t permutations = 10000;             // B
  uint64_t seed = 0;                        // of the permutation draws
  int line = 0;
};

struct Budget {
  std::string name;
  std::string description;
  std::vector<GridBlock> grid;
  std::vector<BudgetOverride> overrides;
  int line = 0;
  // `like = "short"`: the same grid and overrides as that budget, and its claims (a claim that
  // lists `short` is decided here too, with its exclusions at `short`).
  std::string like;
  std::optional<SequentialDesign> sequential;
  bool covers(const std::string& group, const std::string& env) const;
  // The budget whose name claims and exclusions use: `like`, or this one.
  const std::string& claims_budget() const { return like.empty() ? name : like; }
  // The grid block that runs `group` on `env` (nullptr: none).
  const GridBlock* block_of(const std::string& group, const std::string& env) const;
  // Seeds of stage `stage` (0-based) of a block: stage 0 is the block's own seeds; stage s > 0 the
  // next n after the largest of them, (s - 1) n + 1 ... s n past it.
  std::vector<uint64_t> stage_seeds(const GridBlock& block, int stage) const;
};

enum class ClaimKind { compare, ranking, value, threshold, analytic, sensitivity, equivalence, count };
std::string to_string(ClaimKind kind);

// Which way is better on a claim's metric. Compare, count, ranking and equivalence claims have one
// (the file's `direction`, or lower for step counts and loss variance); the other kinds have none.
enum class Direction { higher, lower };
std::string to_string(Direction d);

// A row that a budget does not test, decided before its runs by a written rule (SCHEMA.md, "Which
// rows a budget tests"): at `budget`, the rows on `envs` (all when empty) against the groups in
// `worse` (all when empty) are computed and shown but left out of the Holm families.
struct Exclusion {
  std::string budget;
  std::vector<std::string> envs, worse;
  std::string rule, reason;
  bool covers(const std::string& budget, const std::string& env, const std::string& other) const;
};

struct Claim {
  std::string id, says, where, note;
  ClaimKind kind = ClaimKind::compare;
  std::vector<std::string> budgets;
  std::string not_evaluated;  // non-empty: untestable here, with the reason
  std::vector<std::string> envs;
  std::string metric;
  std::string test;             // resolved default when the file leaves it out
  std::string require = "all";  // all | any
  int final_k = 0;              // 0: the paper's [stats] final_k
  std::optional<double> threshold;  // steps_to_threshold
  std::optional<std::pair<int64_t, int64_t>> window;  // window_return: first and last env step
  std::string column;               // mean_q / loss_variance column (resolved default)
  // compare: better vs each of worse, or explicit (better, worse) pairs
  std::string better;
  std::vector<std::string> worse;
  std::vector<std::pair<std::string, std::string>> pairs;
  std::optional<Direction> direction;  // resolved default; none for value, threshold, sensitivity, analytic
  // compare across envs: the first group of each pair on each of `envs` against the second on each
  // of these (e.g. one algorithm on Swimmer against itself on the previous tasks)
  std::vector<std::string> versus_envs;
  // equivalence: every pair of `groups` (or the explicit `pairs`), within +-margin (absolute) or
  // +-margin_rel x |mean of the pair's two group means|; test tost (both sides) or noninferiority
  // (first not worse than second by more than the margin, in `direction`).
  std::optional<double> margin, margin_rel;
  // margin_rel measured from the second group of each pair alone (`margin_of = "second"`: a
  // reference such as a published source) instead of the pair's mean; and at least
  // margin_floor_sd x that group's across-seed standard deviation (ddof 1).
  bool margin_of_second = false;
  double margin_floor_sd = 0.0;
  std::map<std::string, double> margins;  // margin given per env (a table); then `margin` is empty
  double margin_for(const std::string& env) const;  // the absolute margin, when one is given
  // The level a relative margin or tolerance is measured from (default 0): margin_rel x |pair mean -
  // origin|, tolerance_rel x |value - origin| (e.g. the random policy's return, for signed scores).
  std::optional<double> origin;
  std::map<std::string, double> origins;  // per env
  double origin_for(const std::string& env) const;
  // count with several `better` groups (better_rule = "any"): an env is won when one of them beats
  // every one of `worse`, lost when one of `worse` beats every one of them.
  std::vector<std::string> better_set;
  // count: "better beats every one of worse on at least / at most k of the envs"
  std::optional<int> at_least, at_most;
  // ranking: tiers, best first
  std::vector<std::vector<std::string>> order;
  // value / threshold
  std::string group;
  std::map<std::string, double> values;  // env -> the paper's value
  std::string value_label;
  std::optional<double> tolerance, tolerance_rel;
  std::string op;  // ">" or "<"
  double bound = 0.0;
  // analytic
  std::string check;
  // sensitivity: the spread of the metric across `stable`'s groups is smaller than across `sensitive`'s
  std::vector<std::string> stable, sensitive;
  std::vector<Exclusion> exclusions;
  int line = 0;

  std::vector<std::string> groups() const;  // every group the claim needs, in order of mention
};

struct PaperNumber {
  std::string where, what, algo, env, note;
  double value = 0.0;
  std::optional<double> std, n, steps;
};

struct ContextNumber {
  std::string source, protocol, algo, env;
  double value = 0.0;
  std::optional<double> std, n, steps;
};

struct StatsSettings {
  double alpha = 0.05;
  double target_power = 0.8;
  int final_k = 5;
  int bootstrap_resamples = 10000;
  std::string margin_rule;  // the paper's one rule for margins, tolerances and bounds, in words
};

struct Reference {
  std::string file;  // as given to the loader (for messages)
  std::string id, title, authors, seed_file;
  std::vector<std::string> deviations;
  StatsSettings stats;
  std::vector<Group> groups;
  std::vector<Budget> budgets;  // in file order
  std::vector<Claim> claims;
  std::vector<PaperNumber> paper_numbers;
  std::vector<ContextNumber> context;
  // [normalization]: each task's random-policy return (the 0 of normalised scores in the report's
  // aggregate section) and the command that measured them.
  std::map<std::string, double> random_return;
  std::string normalization_source;

  const Group& group(const std::string& name) const;    // Error listing the names
  const Budget& budget(const std::string& name) const;  // Error listing the names
  bool has_budget(const std::string& name) const;
};

// `source` names the text in errors ("reference/spac.toml"); when `expected_id` is given the
// paper's id must equal it (the file name).
Reference parse_reference(const std::string& text, const std::string& source, const std::string& expected_id = "");
Reference load_reference(const std::filesystem::path& file);  // expected_id = the file's stem

// Metric names the engine computes (see SCHEMA.md); `diagnostic:<column>` is accepted as well.
bool is_known_metric(const std::string& metric);

}  // namespace rlrepro::replicate
