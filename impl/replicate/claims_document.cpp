#include "replicate/claims_document.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro::replicate {

using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- writing ----------------------------------------------------------------------------------

json interval(const Interval& i) { return {i.low, i.high}; }

template <class T>
void put(json& j, const char* key, const std::optional<T>& v) {
  if (v) j[key] = *v;
}
void put(json& j, const char* key, const std::optional<Interval>& v) {
  if (v) j[key] = interval(*v);
}
// A nullable number: null in the file when it is not finite.
void put_nullable(json& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = std::isfinite(*v) ? json(*v) : json(nullptr);
}
void put_nonempty(json& j, const char* key, const std::string& v) {
  if (!v.empty()) j[key] = v;
}

json interval_estimate(const IntervalEstimateRecord& e) {
  return {{"estimate", e.estimate}, {"low", e.low}, {"high", e.high}, {"resamples", e.resamples}};
}

json seeds_needed(const SeedsNeededRecord& s) {
  return {{"reached", s.reached}, {"seeds", s.seeds}, {"alpha", s.alpha}, {"target_power", s.target_power}};
}

json effect(const Effect& e) {
  json j = json::object();
  put(j, "mean_difference", e.mean_difference);
  put(j, "in_claimed_direction", e.in_claimed_direction);
  put(j, "probability_of_improvement", e.probability_of_improvement);
  put_nullable(j, "cohens_d", e.cohens_d);
  put(j, "ci95", e.ci95);
  if (e.region) j["region"] = {e.region->low, std::isinf(e.region->high) ? json("inf") : json(e.region->high)};
  put(j, "ci_1m2alpha", e.ci_1m2alpha);
  put(j, "range_difference", e.range_difference);
  put(j, "resamples", e.resamples);
  return j;
}

json welch(const WelchStatistics& w) {
  json j = json::object();
  put(j, "t", w.t);
  put(j, "df", w.df);
  put(j, "t_low", w.t_low);
  put(j, "t_high", w.t_high);
  put(j, "standard_error", w.standard_error);
  return j;
}

json adastop(const AdaStopRecord& a) {
  json j = {{"decision", a.decision}, {"interim", a.interim},       {"of", a.of},
            {"seeds_per_group", a.seeds_per_group}, {"seeds", a.seeds}, {"statistic", a.statistic},
            {"boundary", std::isfinite(a.boundary) ? json(a.boundary) : json(nullptr)},   {"scale", a.scale},           {"alpha", a.alpha},
            {"comparisons", a.comparisons}};
  put(j, "expected_last_stage", a.expected_last_stage);
  return j;
}

json measurements(const std::vector<Measurement>& ms) {
  json j = json::array();
  for (const auto& m : ms) j.push_back(to_json(m));
  return j;
}

json verdict_counts(const std::map<Verdict, int>& counts) {
  json j = json::object();
  for (const auto& [v, n] : counts) j[verdict_text(v)] = n;
  return j;
}

json sequential(const SequentialRecord& q) {
  json open = json::array(), expected = json::array();
  for (const auto& [g, env] : q.open_pairs) open.push_back({g, env});
  for (const auto& e : q.expected_last_stage) expected.push_back({e.group, e.env, e.stage});
  return {{"n", q.n},
          {"K", q.K},
          {"spending", q.spending},
          {"permutations", q.permutations},
          {"seed", q.seed},
          {"boundary", q.boundary},
          {"comparisons", q.comparisons},
          {"alpha_comparisons", q.alpha_comparisons},
          {"alpha_other_rows", q.alpha_other_rows},
          {"other_rows", q.other_rows},
          {"interims_run", q.interims_run},
          {"done", q.done},
          {"boundaries", q.boundaries},
          {"level_spent", q.level_spent},
          {"next_stage", q.next_stage},
          {"waiting", q.waiting},
          {"open_pairs", open},
          {"expected_last_stage", expected}};
}

// ---- reading ----------------------------------------------------------------------------------
// Every reader takes the value and its path in the file, so an error says where it is.

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  fail("claims.json: ", path.empty() ? std::string("the document") : path, ": ", what,
       " (written by another rlrepro version? rerun `rlrepro analyze`)");
}

std::string at(const std::string& path, const char* key) { return path.empty() ? std::string(key) : cat(path, ".", key); }
std::string at(const std::string& path, size_t i) { return cat(path, "[", i, "]"); }

void from(const json& v, const std::string& p, std::string& out) {
  if (!v.is_string()) bad(p, "expected a string");
  out = v.get<std::string>();
}
void from(const json& v, const std::string& p, bool& out) {
  if (!v.is_boolean()) bad(p, "expected true or false");
  out = v.get<bool>();
}
// JSON has no NaN or infinity: a number that was not finite is written as null, and read back as NaN.
void from(const json& v, const std::string& p, double& out) {
  if (v.is_null()) {
    out = kNaN;
    return;
  }
  if (!v.is_number()) bad(p, "expected a number");
  out = v.get<double>();
}
void from(const json& v, const std::string& p, int& out) {
  if (!v.is_number_integer()) bad(p, "expected an integer");
  out = v.get<int>();
}
void from(const json& v, const std::string& p, int64_t& out) {
  if (!v.is_number_integer()) bad(p, "expected an integer");
  out = v.get<int64_t>();
}
// Seeds, counts, sizes: any unsigned type (size_t and uint64_t are one type on LP64 Linux, not everywhere).
template <class U, std::enable_if_t<std::is_unsigned_v<U> && !std::is_same_v<U, bool>, int> = 0>
void from(const json& v, const std::string& p, U& out) {
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0)) bad(p, "expected a non-negative integer");
  out = v.get<U>();
}
void from(const json& v, const std::string& p, json& out) {
  (void)p;
  out = v;
}
void from(const json& v, const std::string& p, Interval& out) {
  if (!v.is_array() || v.size() != 2) bad(p, "expected [low, high]");
  from(v[0], at(p, size_t{0}), out.low);
  if (v[1].is_string() && v[1].get<std::string>() == "inf") out.high = INFINITY;  // an open equivalence region
  else from(v[1], at(p, size_t{1}), out.high);
}
void from(const json& v, const std::string& p, Verdict& out) {
  std::string text;
  from(v, p, text);
  const auto parsed = parse_verdict(text);
  if (!parsed) bad(p, cat("unknown verdict \"", text, "\""));
  out = *parsed;
}
// The readers of the document's own types, declared before the templates that call them.
void from(const json& v, const std::string& p, ExcludedRun& out);
void from(const json& v, const std::string& p, SampleOrigin& out);
void from(const json& v, const std::string& p, Measurement& out);
void from(const json& v, const std::string& p, Effect& out);
void from(const json& v, const std::string& p, WelchStatistics& out);
void from(const json& v, const std::string& p, SeedsNeededRecord& out);
void from(const json& v, const std::string& p, AdaStopRecord& out);
void from(const json& v, const std::string& p, ExclusionRecord& out);
void from(const json& v, const std::string& p, ClaimRow& out);
void from(const json& v, const std::string& p, CheckPartRecord& out);
void from(const json& v, const std::string& p, CheckRecord& out);
void from(const json& v, const std::string& p, EnvOutcome& out);
void from(const json& v, const std::string& p, ClaimResult& out);
void from(const json& v, const std::string& p, RunBuild& out);
void from(const json& v, const std::string& p, ImportedSource& out);
void from(const json& v, const std::string& p, Provenance& out);
void from(const json& v, const std::string& p, IntervalEstimateRecord& out);
void from(const json& v, const std::string& p, NormalizationAnchor& out);
void from(const json& v, const std::string& p, GroupAggregate& out);
void from(const json& v, const std::string& p, ImprovementProbability& out);
void from(const json& v, const std::string& p, AggregateBlock& out);
void from(const json& v, const std::string& p, ExpectedLastStage& out);
void from(const json& v, const std::string& p, SequentialRecord& out);
void from(const json& v, const std::string& p, std::map<Verdict, int>& out);

template <class E, size_t N>
void from_names(const json& v, const std::string& p, E& out, const E (&all)[N], std::string (*name)(E), const char* what) {
  std::string text;
  from(v, p, text);
  for (E e : all)
    if (name(e) == text) {
      out = e;
      return;
    }
  bad(p, cat("unknown ", what, " \"", text, "\""));
}
void from(const json& v, const std::string& p, ClaimKind& out) {
  static const ClaimKind all[] = {ClaimKind::compare,  ClaimKind::ranking,     ClaimKind::value,
                                  ClaimKind::threshold, ClaimKind::analytic,   ClaimKind::sensitivity,
                                  ClaimKind::equivalence, ClaimKind::count};
  from_names(v, p, out, all, static_cast<std::string (*)(ClaimKind)>(&to_string), "claim kind");
}
void from(const json& v, const std::string& p, Direction& out) {
  static const Direction all[] = {Direction::higher, Direction::lower};
  from_names(v, p, out, all, static_cast<std::string (*)(Direction)>(&to_string), "direction");
}
template <class A, class B>
void from(const json& v, const std::string& p, std::pair<A, B>& out) {
  if (!v.is_array() || v.size() != 2) bad(p, "expected a pair");
  from(v[0], at(p, size_t{0}), out.first);
  from(v[1], at(p, size_t{1}), out.second);
}
template <class T>
void from(const json& v, const std::string& p, std::vector<T>& out) {
  if (!v.is_array()) bad(p, "expected a list");
  out.clear();
  out.resize(v.size());
  for (size_t i = 0; i < v.size(); ++i) from(v[i], at(p, i), out[i]);
}
template <class T>
void from(const json& v, const std::string& p, std::map<std::string, T>& out) {
  if (!v.is_object()) bad(p, "expected an object");
  out.clear();
  for (const auto& [k, x] : v.items()) from(x, at(p, k.c_str()), out[k]);
}

// A required field.
template <class T>
void field(const json& obj, const std::string& p, const char* key, T& out) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(p, cat("missing field \"", key, "\""));
  from(*it, at(p, key), out);
}
// An optional one: absent leaves it unset.
template <class T>
void field(const json& obj, const std::string& p, const char* key, std::optional<T>& out) {
  const auto it = obj.find(key);
  if (it == obj.end()) return;
  out.emplace();
  from(*it, at(p, key), *out);
}
// A string or list that is absent when empty.
template <class T>
void field_or_empty(const json& obj, const std::string& p, const char* key, T& out) {
  if (obj.contains(key)) from(obj[key], at(p, key), out);
}
void object_at(const json& v, const std::string& p) {
  if (!v.is_object()) bad(p, "expected an object");
}

void from(const json& v, const std::string& p, ExcludedRun& out) {
  object_at(v, p);
  field(v, p, "seed", out.seed);
  field(v, p, "status", out.status);
  field(v, p, "message", out.message);
}
void from(const json& v, const std::string& p, SampleOrigin& out) {
  object_at(v, p);
  field(v, p, "run", out.run);
  if (!v.contains("commit") || !v["commit"].is_null()) field(v, p, "commit", out.commit);
  field(v, p, "dirty", out.dirty);
}
void from(const json& v, const std::string& p, Measurement& out) {
  object_at(v, p);
  field(v, p, "group", out.group);
  field(v, p, "algo", out.algo);
  field(v, p, "env", out.env);
  field(v, p, "seeds", out.seeds);
  field(v, p, "samples", out.samples);
  size_t n = 0;
  field(v, p, "n", n);
  if (n != out.samples.size()) bad(at(p, "n"), cat(n, " but ", out.samples.size(), " samples"));
  field(v, p, "excluded", out.excluded);
  field(v, p, "origins", out.origins);
  field(v, p, "mean", out.mean);
  field(v, p, "std", out.std);
  field(v, p, "ci95", out.ci95);
  field(v, p, "bootstrap_ci95", out.bootstrap_ci95);
}
void from(const json& v, const std::string& p, Effect& out) {
  object_at(v, p);
  field(v, p, "mean_difference", out.mean_difference);
  field(v, p, "in_claimed_direction", out.in_claimed_direction);
  field(v, p, "probability_of_improvement", out.probability_of_improvement);
  field(v, p, "cohens_d", out.cohens_d);
  field(v, p, "ci95", out.ci95);
  field(v, p, "region", out.region);
  field(v, p, "ci_1m2alpha", out.ci_1m2alpha);
  field(v, p, "range_difference", out.range_difference);
  field(v, p, "resamples", out.resamples);
}
void from(const json& v, const std::string& p, WelchStatistics& out) {
  object_at(v, p);
  field(v, p, "t", out.t);
  field(v, p, "df", out.df);
  field(v, p, "t_low", out.t_low);
  field(v, p, "t_high", out.t_high);
  field(v, p, "standard_error", out.standard_error);
}
void from(const json& v, const std::string& p, SeedsNeededRecord& out) {
  object_at(v, p);
  field(v, p, "reached", out.reached);
  field(v, p, "seeds", out.seeds);
  field(v, p, "alpha", out.alpha);
  field(v, p, "target_power", out.target_power);
}
void from(const json& v, const std::string& p, AdaStopRecord& out) {
  object_at(v, p);
  field(v, p, "decision", out.decision);
  field(v, p, "interim", out.interim);
  field(v, p, "of", out.of);
  field(v, p, "seeds_per_group", out.seeds_per_group);
  field(v, p, "seeds", out.seeds);
  field(v, p, "statistic", out.statistic);
  field(v, p, "boundary", out.boundary);
  field(v, p, "scale", out.scale);
  field(v, p, "alpha", out.alpha);
  field(v, p, "comparisons", out.comparisons);
  field(v, p, "expected_last_stage", out.expected_last_stage);
}
void from(const json& v, const std::string& p, ExclusionRecord& out) {
  object_at(v, p);
  field(v, p, "rule", out.rule);
  field(v, p, "reason", out.reason);
}
void from(const json& v, const std::string& p, ClaimRow& r) {
  object_at(v, p);
  field(v, p, "env", r.env);
  field(v, p, "label", r.label);
  field(v, p, "test", r.test);
  field(v, p, "verdict", r.verdict);
  field(v, p, "reason", r.reason);
  field(v, p, "note", r.note);
  field(v, p, "versus_env", r.versus_env);
  field(v, p, "better", r.better);
  field(v, p, "worse", r.worse);
  field(v, p, "first", r.first);
  field(v, p, "second", r.second);
  field(v, p, "sample", r.sample);
  field(v, p, "stable", r.stable);
  field(v, p, "sensitive", r.sensitive);
  field(v, p, "value", r.value);
  field(v, p, "tolerance", r.tolerance);
  field(v, p, "value_label", r.value_label);
  field(v, p, "bound", r.bound);
  field(v, p, "op", r.op);
  field(v, p, "margin", r.margin);
  field(v, p, "margin_rule", r.margin_rule);
  field(v, p, "power_method", r.power_method);
  field(v, p, "range_stable", r.range_stable);
  field(v, p, "range_sensitive", r.range_sensitive);
  field(v, p, "effect", r.effect);
  field(v, p, "welch", r.welch);
  field(v, p, "power", r.power);
  field(v, p, "p", r.p);
  field(v, p, "p_opposite", r.p_opposite);
  field(v, p, "p_adjusted", r.p_adjusted);
  field(v, p, "p_opposite_adjusted", r.p_opposite_adjusted);
  field(v, p, "family_size", r.family_size);
  field(v, p, "seeds_needed", r.seeds_needed);
  field(v, p, "seeds_needed_opposite", r.seeds_needed_opposite);
  field(v, p, "adastop", r.adastop);
  field(v, p, "excluded_by", r.excluded_by);
}
void from(const json& v, const std::string& p, CheckPartRecord& out) {
  object_at(v, p);
  field(v, p, "what", out.what);
  field(v, p, "expected", out.expected);
  field(v, p, "measured", out.measured);
  field(v, p, "tolerance", out.tolerance);
  field(v, p, "pass", out.pass);
}
void from(const json& v, const std::string& p, CheckRecord& out) {
  object_at(v, p);
  out.document = v;
  field(v, p, "name", out.name);
  field(v, p, "pass", out.pass);
  field(v, p, "parts", out.parts);
}
void from(const json& v, const std::string& p, EnvOutcome& out) {
  object_at(v, p);
  field(v, p, "env", out.env);
  field(v, p, "outcome", out.outcome);
  field(v, p, "rows", out.rows);
  field(v, p, "reproduced", out.reproduced);
  field(v, p, "opposite", out.opposite);
}
void from(const json& v, const std::string& p, ClaimResult& c) {
  object_at(v, p);
  field(v, p, "id", c.id);
  const std::string q = p.empty() ? c.id : cat(p, " (", c.id, ")");  // errors name the claim
  field(v, q, "says", c.says);
  field(v, q, "where", c.where);
  field(v, q, "kind", c.kind);
  field(v, q, "budgets", c.budgets);
  field(v, q, "groups", c.groups);
  field_or_empty(v, q, "note", c.note);
  field_or_empty(v, q, "metric", c.metric);
  field_or_empty(v, q, "column", c.column);
  field_or_empty(v, q, "test", c.test);
  field_or_empty(v, q, "require", c.require);
  field_or_empty(v, q, "check", c.check);
  field(v, q, "window", c.window);
  field(v, q, "direction", c.direction);
  field_or_empty(v, q, "envs", c.envs);
  if (v.contains("margin")) {
    if (v["margin"].is_object()) from(v["margin"], at(q, "margin"), c.margin_per_env);
    else field(v, q, "margin", c.margin);
  }
  field(v, q, "margin_rel", c.margin_rel);
  field(v, q, "at_least", c.at_least);
  field(v, q, "at_most", c.at_most);
  field(v, q, "check_result", c.check_result);
  field(v, q, "envs_outcome", c.envs_outcome);
  field(v, q, "verdict", c.verdict);
  field(v, q, "reason", c.reason);
  field(v, q, "decidable", c.decidable);
  std::string evidence;
  field(v, q, "evidence", evidence);
  if (evidence != "empirical" && evidence != "check") bad(at(q, "evidence"), cat("unknown evidence \"", evidence, "\""));
  c.evidence = evidence == "check" ? Evidence::check : Evidence::empirical;
  field(v, q, "rows", c.rows);
}
void from(const json& v, const std::string& p, RunBuild& out) {
  object_at(v, p);
  if (!v.contains("commit") || !v["commit"].is_null()) field(v, p, "commit", out.commit);
  field(v, p, "dirty", out.dirty);
  field(v, p, "runs", out.runs);
}
void from(const json& v, const std::string& p, ImportedSource& out) {
  object_at(v, p);
  field(v, p, "source", out.source);
  field(v, p, "runs", out.runs);
}
void from(const json& v, const std::string& p, Provenance& out) {
  object_at(v, p);
  const std::string a = at(p, "analysis");
  if (!v.contains("analysis")) bad(p, "missing field \"analysis\"");
  object_at(v["analysis"], a);
  field(v["analysis"], a, "commit", out.analysis_commit);
  field(v["analysis"], a, "dirty", out.analysis_dirty);
  field(v, p, "runs", out.runs);
  field(v, p, "run_builds", out.run_builds);
  field(v, p, "imported", out.imported);
  field(v, p, "single_clean_commit", out.single_clean_commit);
  field(v, p, "warnings", out.warnings);
}
void from(const json& v, const std::string& p, IntervalEstimateRecord& out) {
  object_at(v, p);
  field(v, p, "estimate", out.estimate);
  field(v, p, "low", out.low);
  field(v, p, "high", out.high);
  field(v, p, "resamples", out.resamples);
}
void from(const json& v, const std::string& p, NormalizationAnchor& out) {
  object_at(v, p);
  field(v, p, "task", out.task);
  field(v, p, "random", out.random);
  field(v, p, "best", out.best);
}
void from(const json& v, const std::string& p, GroupAggregate& out) {
  object_at(v, p);
  field(v, p, "group", out.group);
  field(v, p, "label", out.label);
  field(v, p, "iqm", out.iqm);
  field(v, p, "mean", out.mean);
  const std::string q = at(p, "profile");
  if (!v.contains("profile")) bad(p, "missing field \"profile\"");
  object_at(v["profile"], q);
  field(v["profile"], q, "tau", out.tau);
  field(v["profile"], q, "fraction", out.fraction);
  field(v["profile"], q, "low", out.low);
  field(v["profile"], q, "high", out.high);
}
void from(const json& v, const std::string& p, ImprovementProbability& out) {
  object_at(v, p);
  field(v, p, "better", out.better);
  field(v, p, "worse", out.worse);
  field(v, p, "poi", out.poi);
}
void from(const json& v, const std::string& p, AggregateBlock& out) {
  object_at(v, p);
  field(v, p, "groups", out.groups);
  field(v, p, "tasks", out.tasks);
  field(v, p, "left_out", out.left_out);
  field(v, p, "metric", out.metric);
  field_or_empty(v, p, "skipped", out.skipped);
  if (!out.skipped.empty()) return;
  field(v, p, "anchors", out.anchors);
  field(v, p, "per_group", out.per_group);
  field(v, p, "probability_of_improvement", out.probability_of_improvement);
}
void from(const json& v, const std::string& p, ExpectedLastStage& out) {
  if (!v.is_array() || v.size() != 3) bad(p, "expected [group, env, stage]");
  from(v[0], at(p, size_t{0}), out.group);
  from(v[1], at(p, size_t{1}), out.env);
  from(v[2], at(p, size_t{2}), out.stage);
}
void from(const json& v, const std::string& p, SequentialRecord& q) {
  object_at(v, p);
  field(v, p, "n", q.n);
  field(v, p, "K", q.K);
  field(v, p, "spending", q.spending);
  field(v, p, "permutations", q.permutations);
  field(v, p, "seed", q.seed);
  field(v, p, "boundary", q.boundary);
  field(v, p, "comparisons", q.comparisons);
  field(v, p, "alpha_comparisons", q.alpha_comparisons);
  field(v, p, "alpha_other_rows", q.alpha_other_rows);
  field(v, p, "other_rows", q.other_rows);
  field(v, p, "interims_run", q.interims_run);
  field(v, p, "done", q.done);
  field(v, p, "boundaries", q.boundaries);
  field(v, p, "level_spent", q.level_spent);
  field(v, p, "next_stage", q.next_stage);
  field(v, p, "waiting", q.waiting);
  field(v, p, "open_pairs", q.open_pairs);
  field(v, p, "expected_last_stage", q.expected_last_stage);
}
void from(const json& v, const std::string& p, std::map<Verdict, int>& out) {
  std::map<std::string, int> by_text;
  from(v, p, by_text);
  for (const auto& [text, n] : by_text) {
    Verdict verdict;
    from(json(text), at(p, text.c_str()), verdict);
    out[verdict] = n;
  }
}

}  // namespace

std::vector<const Measurement*> ClaimRow::sides() const {
  std::vector<const Measurement*> out;
  for (const auto* m : {&better, &worse, &sample, &first, &second})
    if (*m) out.push_back(&**m);
  return out;
}

const char* evidence_text(Evidence e) { return e == Evidence::check ? "check" : "empirical"; }

json to_json(const Measurement& m) {
  json j = {{"group", m.group}, {"algo", m.algo},       {"env", m.env},           {"seeds", m.seeds},
            {"samples", m.samples}, {"n", m.samples.size()}, {"excluded", json::array()}};
  for (const auto& e : m.excluded) j["excluded"].push_back({{"seed", e.seed}, {"status", e.status}, {"message", e.message}});
  if (m.origins) {
    json origins = json::array();
    for (const auto& o : *m.origins)
      origins.push_back({{"run", o.run}, {"commit", o.commit.empty() ? json(nullptr) : json(o.commit)}, {"dirty", o.dirty}});
    j["origins"] = std::move(origins);
  }
  put(j, "mean", m.mean);
  put(j, "std", m.std);
  put(j, "ci95", m.ci95);
  put(j, "bootstrap_ci95", m.bootstrap_ci95);
  return j;
}

json to_json(const ClaimRow& r) {
  json j = {{"env", r.env}, {"label", r.label}, {"test", r.test}, {"verdict", verdict_text(r.verdict)}, {"reason", r.reason}};
  put(j, "note", r.note);
  put(j, "versus_env", r.versus_env);
  for (const auto& [key, m] : {std::pair{"better", &r.better}, {"worse", &r.worse}, {"first", &r.first},
                               {"second", &r.second}, {"sample", &r.sample}})
    if (*m) j[key] = to_json(**m);
  if (r.stable) j["stable"] = measurements(*r.stable);
  if (r.sensitive) j["sensitive"] = measurements(*r.sensitive);
  put(j, "value", r.value);
  put(j, "tolerance", r.tolerance);
  put(j, "value_label", r.value_label);
  put(j, "bound", r.bound);
  put(j, "op", r.op);
  put(j, "margin", r.margin);
  put(j, "margin_rule", r.margin_rule);
  put(j, "power_method", r.power_method);
  put(j, "range_stable", r.range_stable);
  put(j, "range_sensitive", r.range_sensitive);
  if (r.effect) j["effect"] = effect(*r.effect);
  if (r.welch) j["welch"] = welch(*r.welch);
  put_nullable(j, "power", r.power);
  put_nullable(j, "p", r.p);
  put_nullable(j, "p_opposite", r.p_opposite);
  put(j, "p_adjusted", r.p_adjusted);
  put(j, "p_opposite_adjusted", r.p_opposite_adjusted);
  put(j, "family_size", r.family_size);
  if (r.seeds_needed) j["seeds_needed"] = seeds_needed(*r.seeds_needed);
  if (r.seeds_needed_opposite) j["seeds_needed_opposite"] = seeds_needed(*r.seeds_needed_opposite);
  if (r.adastop) j["adastop"] = adastop(*r.adastop);
  if (r.excluded_by) j["excluded_by"] = {{"rule", r.excluded_by->rule}, {"reason", r.excluded_by->reason}};
  return j;
}

CheckRecord read_check_record(const json& j) {
  CheckRecord c;
  from(j, "check_result", c);
  return c;
}

json to_json(const ClaimResult& c) {
  json j = {{"id", c.id},         {"says", c.says},           {"where", c.where},     {"kind", to_string(c.kind)},
            {"budgets", c.budgets}, {"groups", c.groups},     {"verdict", verdict_text(c.verdict)},
            {"reason", c.reason}, {"decidable", c.decidable}, {"evidence", evidence_text(c.evidence)}};
  put_nonempty(j, "note", c.note);
  put_nonempty(j, "metric", c.metric);
  put_nonempty(j, "column", c.column);
  put_nonempty(j, "test", c.test);
  put_nonempty(j, "require", c.require);
  put_nonempty(j, "check", c.check);
  if (c.window) j["window"] = {c.window->first, c.window->second};
  if (c.direction) j["direction"] = to_string(*c.direction);
  if (!c.envs.empty()) j["envs"] = c.envs;
  put(j, "margin", c.margin);
  if (!c.margin_per_env.empty()) j["margin"] = c.margin_per_env;
  put(j, "margin_rel", c.margin_rel);
  put(j, "at_least", c.at_least);
  put(j, "at_most", c.at_most);
  if (c.check_result) j["check_result"] = c.check_result->document;
  if (c.envs_outcome) {
    json per_env = json::array();
    for (const auto& e : *c.envs_outcome)
      per_env.push_back({{"env", e.env}, {"outcome", e.outcome}, {"rows", e.rows}, {"reproduced", e.reproduced},
                         {"opposite", e.opposite}});
    j["envs_outcome"] = std::move(per_env);
  }
  json rows = json::array();
  for (const auto& r : c.rows) rows.push_back(to_json(r));
  j["rows"] = std::move(rows);
  return j;
}

json to_json(const Provenance& p) {
  json builds = json::array(), imported = json::array();
  for (const auto& b : p.run_builds)
    builds.push_back({{"commit", b.commit.empty() ? json(nullptr) : json(b.commit)}, {"dirty", b.dirty}, {"runs", b.runs}});
  for (const auto& i : p.imported) imported.push_back({{"source", i.source}, {"runs", i.runs}});
  return {{"analysis", {{"commit", p.analysis_commit}, {"dirty", p.analysis_dirty}}},
          {"runs", p.runs},
          {"run_builds", builds},
          {"imported", imported},
          {"single_clean_commit", p.single_clean_commit},
          {"warnings", p.warnings}};
}

json to_json(const AggregateBlock& a) {
  json j = {{"groups", a.groups}, {"tasks", a.tasks}, {"left_out", a.left_out}, {"metric", a.metric}};
  if (!a.skipped.empty()) {
    j["skipped"] = a.skipped;
    return j;
  }
  json anchors = json::array(), per_group = json::array(), poi = json::array();
  for (const auto& x : a.anchors) anchors.push_back({{"task", x.task}, {"random", x.random}, {"best", x.best}});
  for (const auto& g : a.per_group)
    per_group.push_back({{"group", g.group},
                         {"label", g.label},
                         {"iqm", interval_estimate(g.iqm)},
                         {"mean", interval_estimate(g.mean)},
                         {"profile", {{"tau", g.tau}, {"fraction", g.fraction}, {"low", g.low}, {"high", g.high}}}});
  for (const auto& p : a.probability_of_improvement)
    poi.push_back({{"better", p.better}, {"worse", p.worse}, {"poi", interval_estimate(p.poi)}});
  j["anchors"] = std::move(anchors);
  j["per_group"] = std::move(per_group);
  j["probability_of_improvement"] = std::move(poi);
  return j;
}

json to_json(const ClaimsDocument& d) {
  json claims = json::array();
  for (const auto& c : d.claims) claims.push_back(to_json(c));
  json j = {{"paper", d.paper},
            {"title", d.title},
            {"budget", d.budget},
            {"alpha", d.alpha},
            {"target_power", d.target_power},
            {"final_k", d.final_k},
            {"holm_family_size", d.holm_family_size},
            {"rows_tested", d.rows_tested},
            {"rows_decided", d.rows_decided},
            {"commit", d.commit},
            {"dirty", d.dirty},
            {"summary", {{"empirical", verdict_counts(d.empirical)}, {"checks", verdict_counts(d.checks)}}},
            {"claims", std::move(claims)}};
  if (d.provenance) j["provenance"] = to_json(*d.provenance);
  if (d.normalization) j["normalization"] = {{"random", d.normalization->first}, {"source", d.normalization->second}};
  if (d.aggregates) {
    json a = json::array();
    for (const auto& b : *d.aggregates) a.push_back(to_json(b));
    j["aggregates"] = std::move(a);
  }
  if (d.sequential) j["sequential"] = sequential(*d.sequential);
  put(j, "alpha_other_rows", d.alpha_other_rows);
  return j;
}

ClaimsDocument read_claims_document(const json& v) {
  ClaimsDocument d;
  const std::string p;
  object_at(v, p);
  field(v, p, "paper", d.paper);
  field(v, p, "title", d.title);
  field(v, p, "budget", d.budget);
  field(v, p, "alpha", d.alpha);
  field(v, p, "target_power", d.target_power);
  field(v, p, "final_k", d.final_k);
  field(v, p, "holm_family_size", d.holm_family_size);
  field(v, p, "rows_tested", d.rows_tested);
  field(v, p, "rows_decided", d.rows_decided);
  field(v, p, "commit", d.commit);
  field(v, p, "dirty", d.dirty);
  field(v, p, "provenance", d.provenance);
  if (!v.contains("summary")) bad(p, "missing field \"summary\"");
  object_at(v["summary"], "summary");
  field(v["summary"], "summary", "empirical", d.empirical);
  field(v["summary"], "summary", "checks", d.checks);
  field(v, p, "claims", d.claims);
  if (v.contains("normalization")) {
    const json& n = v["normalization"];
    object_at(n, "normalization");
    d.normalization.emplace();
    field(n, "normalization", "random", d.normalization->first);
    field(n, "normalization", "source", d.normalization->second);
  }
  field(v, p, "aggregates", d.aggregates);
  field(v, p, "sequential", d.sequential);
  field(v, p, "alpha_other_rows", d.alpha_other_rows);
  return d;
}

ClaimsDocument load_claims_document(const std::filesystem::path& file) {
  json j;
  try {
    j = json::parse(read_file(file));
  } catch (const json::exception& e) {
    fail(file.string(), ": not JSON (", e.what(), ")");
  }
  try {
    return read_claims_document(j);
  } catch (const Error& e) {
    fail(file.string(), ": ", e.what());
  }
}

}  // namespace rlrepro::replicate
