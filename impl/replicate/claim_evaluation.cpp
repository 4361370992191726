#include "replicate/claim_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "core/build_info.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/rng.hpp"
#include "stats/one_sample.hpp"
#include "replicate/aggregate_summary.hpp"
#include "replicate/sequential_decision.hpp"
#include "replicate/spec_hash.hpp"
#include "replicate/verdict.hpp"
#include "stats/bootstrap.hpp"
#include "stats/compare.hpp"
#include "stats/descriptive.hpp"
#include "stats/equivalence.hpp"
#include "stats/holm.hpp"
#include "stats/mann_whitney.hpp"
#include "stats/power.hpp"
#include "stats/welch.hpp"

namespace rlrepro::replicate {

using json = nlohmann::json;
using stats::MeanInterval;
using stats::one_sample_t_p;
using stats::t_interval;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  ClaimRow doc;  // what claims.json says of the row
  bool usable = false;
  std::string unusable_reason;
  double p_claim = kNaN, p_opp = kNaN;
  bool ci_rule = false;  // value/ci_contains: reproduced unless the value is rejected
  // For seeds needed at the family level (compare and equivalence rows).
  bool has_power = false;
  double difference = 0.0, std_x = 0.0, std_y = 0.0;
  std::optional<stats::MarginTest> margin_test;  // equivalence rows: which margin test the power is of
  double margin = 0.0;
  // The row's claim and its opposite in words ("SPAC" + "higher than PPO"), and whether the
  // observed effect lies on the claimed side (it decides "leans against" from "inconclusive").
  std::string subject, claimed, opposite_subject, opposite;
  bool claimed_side = true;
  std::string phrase_group;  // whose steps the metric phrase names (the budget's grid for it)
  std::string other_group;   // the group compared against (worse, second), for exclusions
  const Exclusion* excluded = nullptr;  // not tested at this budget, by this written rule
  // Comparison rows (compare_row): the per-seed values, signed so that the claimed direction is
  // x > y, and what identifies the comparison (rows with the same key test the same thing).
  bool comparison = false;
  std::string comparison_key, better_env, worse_env;
  std::map<uint64_t, double> x_by_seed, y_by_seed;
  bool sequential = false;  // decided by AdaStop at a sequential budget
};

struct Evaluated {
  const Claim* claim = nullptr;
  ClaimResult doc;
  std::vector<Row> rows;
  bool decidable = false;
  std::optional<Verdict> fixed_verdict;  // when not decided by rows
  std::string fixed_reason;
};

std::string label_of(const Reference& ref, const std::string& group) {
  const std::string& l = ref.group(group).label;
  return l.empty() ? group : l;
}

// Numbers we computed, in reasons: levels and powers (0.05, 0.8, not 0.050000000000000003) and margins
// measured from the data (132.9, not 132.92553333333333), to the four digits the measurement cell shows.
// A number a person wrote (a margin, a threshold) keeps number_text's exact form.
std::string fmt_computed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

MetricSpec metric_spec(const Claim& c, const Reference& ref) {
  MetricSpec m;
  m.metric = c.metric;
  m.final_k = c.final_k > 0 ? c.final_k : ref.stats.final_k;
  m.threshold = c.threshold;
  m.window = c.window;
  m.column = c.column;
  return m;
}

Measurement measurement(const Reference& ref, const std::string& claim_id, const std::string& group,
                        const std::string& env, const GroupSample& s) {
  Measurement m;
  m.group = group;
  m.algo = ref.group(group).algo;
  m.env = env;
  m.seeds = s.seeds;
  m.samples = s.values;
  m.excluded = s.excluded;
  if (!s.origins.empty()) {
    m.origins.emplace();
    for (const auto& o : s.origins) m.origins->push_back({o.hash, o.commit, o.dirty});
  }
  if (!s.values.empty()) m.mean = stats::mean(s.values);
  if (s.values.size() >= 2) {
    const MeanInterval ci = t_interval(s.values);
    m.std = ci.std;
    m.ci95 = Interval{ci.low, ci.high};
    if (ci.std > 0) {
      Rng rng(fnv1a64(claim_id + "/" + group + "/" + env));
      stats::BootstrapOptions opt;
      opt.resamples = ref.stats.bootstrap_resamples;
      opt.method = stats::BootstrapMethod::percentile;
      const auto b = stats::bootstrap_ci(s.values, stats::mean_statistic(), rng, opt);
      m.bootstrap_ci95 = Interval{b.low, b.high};
    }
  }
  return m;
}

bool all_equal(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
}

// The two groups' values as x and y, negated for a lower-is-better metric so that every test looks
// for "x above y" ("worse" is always "below"); false, with the reason on the row, when either group
// has fewer than 2 usable runs.
bool signed_pair(const Claim& c, const std::string& a, const GroupSample& sa, const std::string& b,
                 const GroupSample& sb, Row& row, std::vector<double>& x, std::vector<double>& y) {
  if (sa.values.size() < 2 || sb.values.size() < 2) {
    row.unusable_reason = cat("too few usable runs (", a, ": ", sa.values.size(), ", ", b, ": ", sb.values.size(),
                              "; at least 2 each)");
    return false;
  }
  const double sign = c.direction == Direction::lower ? -1.0 : 1.0;
  for (double v : sa.values) x.push_back(sign * v);
  for (double v : sb.values) y.push_back(sign * v);
  return true;
}

// "better beats worse" on one env.
// versus_env: the env of `worse` when the claim compares across envs (empty: the same env).
Row compare_row(const Reference& ref, const Claim& c, const std::string& better, const std::string& worse,
                const std::string& env, const SampleSource& source, const std::string& versus_env = "") {
  const MetricSpec m = metric_spec(c, ref);
  const std::string worse_env = versus_env.empty() ? env : versus_env;
  const GroupSample sb = source(better, env, m);
  const GroupSample sw = source(worse, worse_env, m);
  Row row;
  const char* rel = c.direction == Direction::lower ? " < " : " > ";
  const std::string on_b = versus_env.empty() ? "" : " on " + env, on_w = versus_env.empty() ? "" : " on " + worse_env;
  row.doc.env = env;
  row.doc.label = better + on_b + rel + worse + on_w;
  row.doc.better = measurement(ref, c.id, better, env, sb);
  row.doc.worse = measurement(ref, c.id, worse, worse_env, sw);
  row.doc.test = c.test;
  if (!versus_env.empty()) row.doc.versus_env = versus_env;
  const std::string rel_word = c.direction == Direction::lower ? "lower than " : "higher than ";
  row.phrase_group = better;
  row.other_group = worse;
  row.subject = label_of(ref, better) + on_b;
  row.claimed = rel_word + label_of(ref, worse) + on_w;
  row.opposite_subject = label_of(ref, worse) + on_w;
  row.opposite = rel_word + label_of(ref, better) + on_b;
  row.comparison = true;
  row.better_env = env;
  row.worse_env = worse_env;
  row.comparison_key = cat(m.metric, "|", m.final_k, "|", m.threshold ? number_text(*m.threshold) : "", "|",
                           m.window ? cat(m.window->first, "-", m.window->second) : "", "|", m.column, "|",
                           c.direction ? to_string(*c.direction) : "", "|", better, "|", env, "|", worse, "|", worse_env);
  {
    const double sign = c.direction == Direction::lower ? -1.0 : 1.0;
    for (size_t i = 0; i < sb.values.size(); ++i) row.x_by_seed[sb.seeds[i]] = sign * sb.values[i];
    for (size_t i = 0; i < sw.values.size(); ++i) row.y_by_seed[sw.seeds[i]] = sign * sw.values[i];
  }
  std::vector<double> x, y;
  if (!signed_pair(c, better, sb, worse, sw, row, x, y)) return row;
  row.usable = true;
  const double diff = stats::mean(x) - stats::mean(y);
  row.claimed_side = diff > 0;
  Effect effect;
  effect.mean_difference = diff;
  effect.in_claimed_direction = "positive means the claimed direction";
  effect.probability_of_improvement = stats::probability_of_improvement(x, y);
  if (all_equal(x) && all_equal(y)) {
    // Zero spread on both sides: the order of the means is certain, the t statistic undefined.
    row.p_claim = diff > 0 ? 0.0 : 1.0;
    row.p_opp = diff < 0 ? 0.0 : 1.0;
    row.doc.note = "every run of both groups gave the same value; the order of the means is exact";
  } else {
    const stats::OneSidedComparison cmp = stats::one_sided_compare(x, y, ref.stats.alpha, ref.stats.target_power);
    effect.cohens_d = cmp.cohens_d;
    effect.ci95 = Interval{cmp.ci95_low, cmp.ci95_high};
    row.doc.power = cmp.power;
    row.has_power = true;
    row.difference = diff;
    row.std_x = cmp.std_better;
    row.std_y = cmp.std_worse;
    if (c.test == "mann_whitney") {
      row.p_claim = stats::mann_whitney_u(x, y, stats::Alternative::greater).p;
      row.p_opp = stats::mann_whitney_u(y, x, stats::Alternative::greater).p;
    } else {
      row.p_claim = cmp.welch.p;
      row.p_opp = stats::welch_t_test(y, x, stats::Alternative::greater).p;
      row.doc.welch = WelchStatistics{};
      row.doc.welch->t = cmp.welch.t;
      row.doc.welch->df = cmp.welch.df;
    }
  }
  row.doc.effect = effect;
  return row;
}

// "first and second are equivalent within the margin" (tost), or "first is not worse than second
// by more than the margin" (noninferiority), on one env.
Row equivalence_row(const Reference& ref, const Claim& c, const std::string& first, const std::string& second,
                    const std::string& env, const SampleSource& source) {
  const MetricSpec m = metric_spec(c, ref);
  const GroupSample sa = source(first, env, m);
  const GroupSample sb = source(second, env, m);
  Row row;
  const bool tost = c.test == "tost";
  row.doc.env = env;
  row.doc.label = tost ? first + " ≈ " + second : first + " not worse than " + second;
  row.doc.first = measurement(ref, c.id, first, env, sa);
  row.doc.second = measurement(ref, c.id, second, env, sb);
  row.doc.test = c.test;
  std::vector<double> x, y;
  if (!signed_pair(c, first, sa, second, sb, row, x, y)) return row;
  const double level = c.margin_of_second ? stats::mean(sb.values) : 0.5 * (stats::mean(sa.values) + stats::mean(sb.values));
  const double spread_floor = c.margin_floor_sd > 0 && sb.values.size() >= 2 ? c.margin_floor_sd * stats::sample_std(sb.values) : 0.0;
  const double margin = c.margin_rel ? std::max(*c.margin_rel * std::fabs(level - c.origin_for(env)), spread_floor)
                                     : c.margin_for(env);
  row.phrase_group = first;
  row.other_group = second;
  const std::string margin_text = c.margin_rel ? fmt_computed(margin) : number_text(margin);
  if (tost) {
    row.subject = row.opposite_subject = label_of(ref, first) + " and " + label_of(ref, second);
    row.claimed = cat("equivalent within ±", margin_text);
    row.opposite = cat("apart by more than ", margin_text);
  } else {
    row.subject = row.opposite_subject = label_of(ref, first);
    row.claimed = cat("not worse than ", label_of(ref, second), " by more than ", margin_text);
    row.opposite = cat("worse than ", label_of(ref, second), " by more than ", margin_text);
  }
  row.doc.margin = margin;
  if (c.margin_rel)
    row.doc.margin_rule = cat(*c.margin_rel, " x |", c.margin_of_second ? cat(label_of(ref, second), "'s mean") : "mean of the two group means",
                               c.origin_for(env) != 0 ? cat(" - ", number_text(c.origin_for(env))) : std::string(), "|",
                               c.margin_floor_sd > 0 ? cat(", at least ", number_text(c.margin_floor_sd), " x ", label_of(ref, second),
                                                           "'s across-seed sd (", fmt_computed(spread_floor), ")")
                                                     : std::string());
  if (!(margin > 0)) {
    row.unusable_reason = "the relative margin is zero (both group means are zero)";
    return row;
  }
  row.usable = true;
  const double diff = stats::mean(x) - stats::mean(y);
  const double low = -margin, high = tost ? margin : INFINITY;
  row.claimed_side = diff > low && diff < high;
  Effect effect;
  effect.mean_difference = diff;
  effect.region = Interval{low, high};  // high: +inf for non-inferiority
  if (all_equal(x) && all_equal(y)) {
    // Zero spread: the difference is known exactly.
    const bool inside = diff > low && diff < high;
    row.p_claim = inside ? 0.0 : 1.0;
    row.p_opp = inside ? 1.0 : 0.0;
    row.doc.note = "every run of both groups gave the same value; the difference is exact";
  } else {
    // The non-inferiority test is the lower half of TOST over (-margin, margin): its p-values at
    // the lower bound do not depend on the upper one.
    const stats::TostResult t = stats::welch_tost(x, y, -margin, margin);
    const auto ci = stats::welch_difference_interval(x, y, 1.0 - 2.0 * ref.stats.alpha);
    const auto ci95 = stats::welch_difference_interval(x, y, 0.95);
    effect.ci_1m2alpha = Interval{ci.low, ci.high};
    effect.ci95 = Interval{ci95.low, ci95.high};
    row.doc.welch = WelchStatistics{};
    row.doc.welch->df = t.df;
    row.doc.welch->t_low = t.t_low;
    row.doc.welch->standard_error = t.standard_error;
    // Power at the observed difference and spreads, at alpha (stats/power.hpp: Satterthwaite's model
    // of the standard error; non-inferiority by the noncentral t, TOST by the joint probability).
    const double sx = stats::sample_std(x), sy = stats::sample_std(y);
    const int nx = static_cast<int>(x.size()), ny = static_cast<int>(y.size());
    const double alpha = ref.stats.alpha;
    row.has_power = !tost || alpha < 0.5;  // TOST at alpha >= 0.5 is degenerate (t_c <= 0)
    if (row.has_power) {
      row.doc.power = tost ? stats::tost_power(diff, sx, nx, sy, ny, margin, alpha)
                           : stats::noninferiority_power(diff, sx, nx, sy, ny, margin, alpha);
      row.doc.power_method = tost ? "joint probability of the two one-sided Welch rejections, Satterthwaite df"
                                   : "noncentral t at -margin, Satterthwaite df";
    }
    row.difference = diff;
    row.std_x = sx;
    row.std_y = sy;
    row.margin = margin;
    row.margin_test = tost ? stats::MarginTest::tost : stats::MarginTest::noninferiority;
    if (tost) {
      row.doc.welch->t_high = t.t_high;
      row.p_claim = t.p;
      // Outside the region on either side: the two one-sided tests, Bonferroni over the two sides.
      row.p_opp = std::min(1.0, 2.0 * std::min(t.p_below_low, t.p_above_high));
    } else {
      row.p_claim = t.p_above_low;
      row.p_opp = t.p_below_low;
    }
  }
  row.doc.effect = effect;
  return row;
}

Row value_row(const Reference& ref, const Claim& c, const std::string& env, const SampleSource& source) {
  const MetricSpec m = metric_spec(c, ref);
  const GroupSample s = source(c.group, env, m);
  const double value = c.values.at(env);
  Row row;
  row.doc.env = env;
  row.doc.label = cat(c.group, " = ", number_text(value), " (", c.value_label, ")");
  row.doc.sample = measurement(ref, c.id, c.group, env, s);
  row.doc.value = value;
  row.doc.value_label = c.value_label;
  row.doc.test = c.test;
  row.phrase_group = c.group;
  row.subject = row.opposite_subject = label_of(ref, c.group);
  const double tol =
      c.test == "equivalence" ? (c.tolerance ? *c.tolerance : *c.tolerance_rel * std::fabs(value - c.origin_for(env))) : 0.0;
  if (c.test == "equivalence") {
    row.claimed = cat("within ±", number_text(tol), " of the paper's ", number_text(value));
    row.opposite = cat("more than ", number_text(tol), " away from the paper's ", number_text(value));
  } else {
    row.claimed = cat("consistent with the paper's ", number_text(value));
    row.opposite = cat("different from the paper's ", number_text(value));
  }
  if (s.values.size() < 2) {
    row.unusable_reason = cat("too few usable runs (", c.group, ": ", s.values.size(), "; at least 2)");
    return row;
  }
  row.usable = true;
  using stats::Alternative;
  if (c.test == "equivalence") {
    row.claimed_side = std::fabs(stats::mean(s.values) - value) < tol;
    row.doc.tolerance = tol;
    row.p_claim = std::max(one_sample_t_p(s.values, value - tol, Alternative::greater),
                           one_sample_t_p(s.values, value + tol, Alternative::less));
    row.p_opp = std::min(1.0, 2.0 * std::min(one_sample_t_p(s.values, value - tol, Alternative::less),
                                             one_sample_t_p(s.values, value + tol, Alternative::greater)));
  } else {
    row.ci_rule = true;
    row.p_opp = one_sample_t_p(s.values, value, Alternative::two_sided);
  }
  return row;
}

Row threshold_row(const Reference& ref, const Claim& c, const std::string& env, const SampleSource& source) {
  const MetricSpec m = metric_spec(c, ref);
  const GroupSample s = source(c.group, env, m);
  Row row;
  row.doc.env = env;
  row.doc.label = cat(c.group, " ", c.op, " ", number_text(c.bound));
  row.doc.sample = measurement(ref, c.id, c.group, env, s);
  row.doc.bound = c.bound;
  row.doc.op = c.op;
  row.doc.test = c.test;
  row.phrase_group = c.group;
  row.subject = row.opposite_subject = label_of(ref, c.group);
  row.claimed = cat(c.op == ">" ? "above " : "below ", number_text(c.bound));
  row.opposite = cat(c.op == ">" ? "below " : "above ", number_text(c.bound));
  if (!s.values.empty())
    row.claimed_side = c.op == ">" ? stats::mean(s.values) > c.bound : stats::mean(s.values) < c.bound;
  if (s.values.size() < 2) {
    row.unusable_reason = cat("too few usable runs (", c.group, ": ", s.values.size(), "; at least 2)");
    return row;
  }
  row.usable = true;
  using stats::Alternative;
  const Alternative claimed = c.op == ">" ? Alternative::greater : Alternative::less;
  const Alternative opposite = c.op == ">" ? Alternative::less : Alternative::greater;
  row.p_claim = one_sample_t_p(s.values, c.bound, claimed);
  row.p_opp = one_sample_t_p(s.values, c.bound, opposite);
  return row;
}

// Range (max - min) of the group means: how much the metric moves when the coefficient changes.
double range_of_means(const std::vector<std::vector<double>>& groups) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& g : groups) {
    const double m = stats::mean(g);
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  return hi - lo;
}

// "stable's range < sensitive's range", by a percentile bootstrap that resamples the seeds of
// every group independently (each keeps its size). p = (#{d* <= 0} + 1) / (B + 1) with
// d = range(sensitive) - range(stable): the smallest one-sided level at which the percentile
// interval of d excludes 0 in the claimed direction.
Row sensitivity_row(const Reference& ref, const Claim& c, const std::string& env, const SampleSource& source) {
  const MetricSpec m = metric_spec(c, ref);
  Row row;
  row.doc.env = env;
  row.doc.label = cat("range(", join(c.sensitive), ") > range(", join(c.stable), ")");
  row.doc.test = c.test;
  std::vector<std::vector<double>> stable, sensitive;
  std::vector<Measurement> js, jn;
  std::string short_of;
  for (const auto& g : c.stable) {
    const GroupSample s = source(g, env, m);
    js.push_back(measurement(ref, c.id, g, env, s));
    if (s.values.size() < 2) short_of += cat(" ", g, ": ", s.values.size());
    stable.push_back(s.values);
  }
  for (const auto& g : c.sensitive) {
    const GroupSample s = source(g, env, m);
    jn.push_back(measurement(ref, c.id, g, env, s));
    if (s.values.size() < 2) short_of += cat(" ", g, ": ", s.values.size());
    sensitive.push_back(s.values);
  }
  row.doc.stable = std::move(js);
  row.doc.sensitive = std::move(jn);
  std::vector<std::string> stable_labels, sensitive_labels;
  for (const auto& g : c.stable) stable_labels.push_back(label_of(ref, g));
  for (const auto& g : c.sensitive) sensitive_labels.push_back(label_of(ref, g));
  row.phrase_group = c.sensitive.empty() ? std::string() : c.sensitive.front();
  row.subject = row.opposite_subject = "the spread of the group means";
  row.claimed = cat("larger across ", join(sensitive_labels), " than across ", join(stable_labels));
  row.opposite = cat("smaller across ", join(sensitive_labels), " than across ", join(stable_labels));
  if (!short_of.empty()) {
    row.unusable_reason = cat("too few usable runs (", short_of.substr(1), "; at least 2 each)");
    return row;
  }
  row.usable = true;
  const double r_stable = range_of_means(stable), r_sensitive = range_of_means(sensitive);
  const double d = r_sensitive - r_stable;
  row.claimed_side = d > 0;
  Rng rng(fnv1a64(c.id + "/" + env + "/sensitivity"));
  const int B = ref.stats.bootstrap_resamples;
  std::vector<double> reps;
  reps.reserve(static_cast<size_t>(B));
  auto resample = [&](const std::vector<std::vector<double>>& groups) {
    std::vector<std::vector<double>> out;
    for (const auto& g : groups) {
      std::vector<double> r(g.size());
      for (auto& v : r) v = g[rng.uniform_int(g.size())];
      out.push_back(std::move(r));
    }
    return out;
  };
  int at_most_zero = 0, at_least_zero = 0;
  for (int b = 0; b < B; ++b) {
    const double rep = range_of_means(resample(sensitive)) - range_of_means(resample(stable));
    reps.push_back(rep);
    at_most_zero += rep <= 0;
    at_least_zero += rep >= 0;
  }
  std::sort(reps.begin(), reps.end());
  row.p_claim = (at_most_zero + 1.0) / (B + 1.0);
  row.p_opp = (at_least_zero + 1.0) / (B + 1.0);
  row.doc.range_stable = r_stable;
  row.doc.range_sensitive = r_sensitive;
  row.doc.effect = Effect{};
  row.doc.effect->range_difference = d;
  row.doc.effect->ci95 = Interval{stats::quantile_sorted(reps, 0.025), stats::quantile_sorted(reps, 0.975)};
  row.doc.effect->resamples = B;
  return row;
}

std::vector<Row> rows_of(const Reference& ref, const Claim& c, const SampleSource& source) {
  std::vector<Row> rows;
  auto guarded = [&](auto&& make, const std::string& env, const std::string& label) {
    try {
      rows.push_back(make());
    } catch (const std::exception& e) {
      // A claim whose runs failed or whose curves lack a column must not stop the analysis.
      Row r;
      r.doc.env = env;
      r.doc.label = label;
      r.doc.test = c.test;
      r.unusable_reason = cat("could not be computed: ", e.what());
      rows.push_back(std::move(r));
    }
  };
  for (const auto& env : c.envs) {
    switch (c.kind) {
      case ClaimKind::equivalence:
        for (const auto& [a, b] : c.pairs)
          guarded([&] { return equivalence_row(ref, c, a, b, env, source); }, env, a + " vs " + b);
        break;
      case ClaimKind::compare:
      case ClaimKind::count:
        for (const auto& [b, w] : c.pairs) {
          if (c.versus_envs.empty()) {
            guarded([&] { return compare_row(ref, c, b, w, env, source); }, env, b + " vs " + w);
            continue;
          }
          for (const auto& v : c.versus_envs)
            guarded([&] { return compare_row(ref, c, b, w, env, source, v); }, env, b + " vs " + w + " on " + v);
        }
        break;
      case ClaimKind::sensitivity:
        guarded([&] { return sensitivity_row(ref, c, env, source); }, env, "sensitivity");
        break;
      case ClaimKind::ranking: {
        for (size_t t = 0; t + 1 < c.order.size(); ++t)
          for (const auto& a : c.order[t])
            for (const auto& b : c.order[t + 1])
              guarded([&] { return compare_row(ref, c, a, b, env, source); }, env, a + " vs " + b);
        break;
      }
      case ClaimKind::value:
        guarded([&] { return value_row(ref, c, env, source); }, env, c.group);
        break;
      case ClaimKind::threshold:
        guarded([&] { return threshold_row(ref, c, env, source); }, env, c.group);
        break;
      case ClaimKind::analytic:
        break;
    }
  }
  return rows;
}

std::string fmt_p(double p) {
  char buf[32];
  if (p < 1e-4) std::snprintf(buf, sizeof buf, "%.1e", p);
  else std::snprintf(buf, sizeof buf, "%.4f", p);
  return buf;
}

// What a row's metric measures, in words, for its reason ("area under the learning curve over the
// first 20000 steps").
std::string metric_phrase(const Reference& ref, const Claim& c, const std::string& budget, const std::string& group,
                          const std::string& env) {
  int64_t steps = 0;
  if (ref.has_budget(budget))
    for (const auto& blk : ref.budget(budget).grid)
      if (std::find(blk.groups.begin(), blk.groups.end(), group) != blk.groups.end() &&
          std::find(blk.envs.begin(), blk.envs.end(), env) != blk.envs.end())
        steps = blk.steps;
  const int k = c.final_k > 0 ? c.final_k : ref.stats.final_k;
  const std::string over = steps > 0 ? cat(" over the first ", steps, " steps") : std::string();
  const std::string& m = c.metric;
  if (m == "final_return") return cat("final return (mean of the last ", k, " evaluations", steps > 0 ? cat(" up to step ", steps) : "", ")");
  if (m == "auc") return "area under the learning curve" + over;
  if (m == "window_return" && c.window)
    return cat("mean evaluation return from step ", c.window->first, " to step ", c.window->second);
  if (m == "max_return") return "highest evaluation return" + over;
  if (m == "steps_to_threshold") return cat("steps to reach a return of ", c.threshold ? number_text(*c.threshold) : "?", over);
  if (m == "mean_q") return cat("mean ", c.column, over);
  if (m == "loss_variance") return cat("variance of ", c.column, over);
  if (m == "return_jitter") return "evaluation-to-evaluation change of the return in the second half" + over;
  if (m.rfind("diagnostic:", 0) == 0) return cat(m.substr(11), " (mean of the last ", k, " evaluation periods)");
  return m + over;
}

// Seeds per group that would give target power at the strictest Holm level for `effect` (a
// shift in the direction to be shown); nullopt where the row has no power model.
std::optional<stats::SeedsNeeded> seeds_for(const Row& r, double effect, double a, double target_power) {
  if (!r.has_power || !(effect > 0)) return std::nullopt;
  return stats::seeds_needed(effect, r.std_x, r.std_y, a, target_power);
}

std::string seeds_text(const std::optional<stats::SeedsNeeded>& need, double target_power, int family_size,
                       const char* what) {
  if (!need) return "";
  return need->reached ? cat("; about ", need->seeds, " seeds per group would ", what, " at ", fmt_computed(target_power),
                             " power (alpha/", family_size, ")")
                       : cat("; more than ", need->seeds, " seeds per group would be needed to ", what, " at ",
                             fmt_computed(target_power), " power");
}

// The row's verdict and its reason in words, from the Holm-adjusted p-values of both directions
// (reference/SCHEMA.md, "Verdicts"; replicate/verdict.hpp).
void decide_row(Row& r, const std::string& where, double alpha, int family_size, double target_power) {
  if (!r.usable) {
    r.doc.verdict = Verdict::inconclusive;
    r.doc.reason = r.unusable_reason;
    return;
  }
  const double pc = r.doc.p_adjusted.value_or(kNaN), po = r.doc.p_opposite_adjusted.value_or(kNaN);
  const int F = std::max(1, family_size);
  const std::string of = cat(" of ", F);
  const double a_strict = alpha / F;
  if (r.ci_rule) {
    // Reproduced unless the value is rejected (the interval rule of `ci_contains`).
    const bool rejected = std::isfinite(po) && po < alpha;
    r.doc.verdict = rejected ? Verdict::not_reproduced : Verdict::reproduced;
    r.doc.reason = cat(rejected ? r.opposite_subject + " significantly " + r.opposite : r.subject + " " + r.claimed, " ",
                   where, " (the t-interval ", rejected ? "excludes" : "contains", " the value; Holm p = ", fmt_p(po),
                   of, ")");
    return;
  }
  if (std::isfinite(pc) && pc < alpha) {
    r.doc.verdict = Verdict::reproduced;
    r.doc.reason = cat(r.subject, " significantly ", r.claimed, " ", where, ", Holm p = ", fmt_p(pc), of);
    return;
  }
  if (std::isfinite(po) && po < alpha) {
    r.doc.verdict = Verdict::not_reproduced;
    r.doc.reason = cat(r.opposite_subject, " significantly ", r.opposite, " ", where, ", Holm p = ", fmt_p(po), of);
    return;
  }
  const bool tost = r.margin_test && *r.margin_test == stats::MarginTest::tost;
  if (!r.claimed_side) {
    // Opposite side observed, not significant: more seeds would more likely show the opposite.
    r.doc.verdict = Verdict::leans_against;
    // The shift that the opposite test would have to show: the difference itself (compare), its
    // distance beyond the margin (non-inferiority: below -margin; TOST: outside on the nearer side,
    // tested at alpha/2 on each side).
    std::optional<stats::SeedsNeeded> need;
    if (r.margin_test)
      need = seeds_for(r, tost ? std::fabs(r.difference) - r.margin : -(r.difference + r.margin),
                       tost ? a_strict / 2 : a_strict, target_power);
    else
      need = seeds_for(r, -r.difference, a_strict, target_power);
    if (need) r.doc.seeds_needed_opposite = SeedsNeededRecord{need->reached, need->seeds, a_strict, target_power};
    r.doc.reason = cat("observed: ", r.opposite_subject, " ", r.opposite, " ", where, ", not significant (Holm p = ",
                   fmt_p(po), of, ", raw ", fmt_p(r.p_opp), ")",
                   seeds_text(need, target_power, F, "decide this opposite direction"));
    return;
  }
  r.doc.verdict = Verdict::inconclusive;
  std::optional<stats::SeedsNeeded> need;
  if (r.has_power && r.margin_test) {
    need = stats::margin_seeds_needed(*r.margin_test, r.difference, r.std_x, r.std_y, r.margin, a_strict, target_power);
  } else {
    need = seeds_for(r, r.difference, a_strict, target_power);
  }
  if (need) r.doc.seeds_needed = SeedsNeededRecord{need->reached, need->seeds, a_strict, target_power};
  const std::string power =
      r.doc.power && std::isfinite(*r.doc.power) ? cat("; power ", fmt_p(*r.doc.power), " at the observed effect") : "";
  r.doc.reason = cat("observed: ", r.subject, " ", r.claimed, " ", where, ", not significant (Holm p = ", fmt_p(pc), of,
                 ", raw ", fmt_p(r.p_claim), ")", power, seeds_text(need, target_power, F, "give"));
}

// A row's short name in a claim's reason: "InvertedPendulum-v4 spac > ppo".
std::string row_name(const Row& r) { return cat(r.doc.env, " ", r.doc.label); }

// The claim's verdict from its rows (require = all: every row must be reproduced; any: one is
// enough), and a reason that names the rows that decided it.
Verdict aggregate(const std::vector<Row>& rows, const std::string& require, std::string& reason) {
  std::vector<const Row*> rep, notrep, leans;
  for (const auto& r : rows) {
    if (r.doc.verdict == Verdict::reproduced) rep.push_back(&r);
    if (r.doc.verdict == Verdict::not_reproduced) notrep.push_back(&r);
    if (r.doc.verdict == Verdict::leans_against) leans.push_back(&r);
  }
  const size_t n = rows.size();
  if (n == 0) {
    reason = "no rows";
    return Verdict::inconclusive;
  }
  auto named = [](const std::vector<const Row*>& rs) {
    std::string out;
    for (size_t i = 0; i < rs.size() && i < 3; ++i) out += cat(i ? "; " : "", row_name(*rs[i]), " (", rs[i]->doc.reason, ")");
    if (rs.size() > 3) out += cat("; and ", rs.size() - 3, " more");
    return out;
  };
  const std::string tally = cat(rep.size(), " of ", n, " rows reproduced, ", notrep.size(), " not reproduced, ",
                                leans.size(), " leaning against");
  if (require == "any") {
    if (!rep.empty()) {
      reason = cat(tally, "; decided by ", named(rep));
      return Verdict::reproduced;
    }
    if (notrep.size() == n) {
      reason = cat(tally, "; decided by ", named(notrep));
      return Verdict::not_reproduced;
    }
    if (notrep.size() + leans.size() == n) {
      reason = cat(tally, "; ", named(leans));
      return Verdict::leans_against;
    }
    reason = tally;
    return Verdict::inconclusive;
  }
  if (!notrep.empty()) {
    reason = cat(tally, "; decided by ", named(notrep));
    return Verdict::not_reproduced;
  }
  if (rep.size() == n) {
    reason = cat(tally, n == 1 ? "; " + named(rep) : std::string());
    return Verdict::reproduced;
  }
  if (!leans.empty()) {
    reason = cat(tally, "; ", named(leans));
    return Verdict::leans_against;
  }
  reason = tally;
  return Verdict::inconclusive;
}

// kind count: an env is a win when `better` beats every one of `worse` there (all its rows
// reproduced), a loss when some row shows the opposite, undecided otherwise.
Verdict aggregate_count(const Claim& c, const std::vector<Row>& rows, std::string& reason, std::vector<EnvOutcome>& per_env) {
  int wins = 0, losses = 0;
  per_env.clear();
  std::vector<std::string> won, lost;
  for (const auto& env : c.envs) {
    int rep = 0, opp = 0, total = 0;
    for (const auto& r : rows) {
      if (r.doc.env != env) continue;
      ++total;
      rep += r.doc.verdict == Verdict::reproduced;
      opp += r.doc.verdict == Verdict::not_reproduced;
    }
    const char* outcome = opp > 0 ? "loss" : (total > 0 && rep == total ? "win" : "undecided");
    if (!c.better_set.empty()) {
      // Several `better` groups: won when one of them beats every worse group, lost when one worse
      // group beats every one of them.
      auto verdict_of = [&](const std::string& b, const std::string& w) {
        for (const auto& r : rows)
          if (r.doc.env == env && r.phrase_group == b && r.other_group == w) return r.doc.verdict;
        return Verdict::inconclusive;
      };
      bool won = false, lost = false;
      for (const auto& b : c.better_set) {
        bool all = true;
        for (const auto& w : c.worse) all = all && verdict_of(b, w) == Verdict::reproduced;
        won = won || all;
      }
      for (const auto& w : c.worse) {
        bool all = true;
        for (const auto& b : c.better_set) all = all && verdict_of(b, w) == Verdict::not_reproduced;
        lost = lost || all;
      }
      outcome = won ? "win" : (lost ? "loss" : "undecided");
    }
    if (std::string(outcome) == "win") ++wins, won.push_back(env);
    if (std::string(outcome) == "loss") ++losses, lost.push_back(env);
    per_env.push_back({env, outcome, total, rep, opp});
  }
  const int n = static_cast<int>(c.envs.size());
  const int undecided = n - wins - losses;
  const std::string tally = cat(wins, " of ", n, " envs shown", won.empty() ? "" : " (" + join(won) + ")", ", ", losses,
                                " shown against", lost.empty() ? "" : " (" + join(lost) + ")", ", ", undecided,
                                " undecided");
  if (c.at_least) {
    const int k = *c.at_least;
    reason = cat(tally, "; the claim needs at least ", k);
    if (wins >= k) return Verdict::reproduced;
    if (n - losses < k) return Verdict::not_reproduced;
    return Verdict::inconclusive;
  }
  const int k = *c.at_most;
  reason = cat(tally, "; the claim allows at most ", k);
  if (wins > k) return Verdict::not_reproduced;
  if (losses >= n - k) return Verdict::reproduced;
  return Verdict::inconclusive;
}

// Seeds as text: "5-14" when consecutive, else a list.
std::string seed_range(const std::vector<uint64_t>& seeds) {
  if (seeds.empty()) return "none";
  bool consecutive = true;
  for (size_t i = 1; i < seeds.size(); ++i) consecutive = consecutive && seeds[i] == seeds[i - 1] + 1;
  if (consecutive && seeds.size() > 2) return cat(seeds.front(), "-", seeds.back());
  std::string out;
  for (size_t i = 0; i < seeds.size(); ++i) out += cat(i ? ", " : "", seeds[i]);
  return out;
}

// A comparison row's verdict from AdaStop's decision of its comparison (reference/SCHEMA.md,
// "Sequential budgets"): larger in the claimed direction -> reproduced, smaller -> not reproduced,
// equal at the last interim -> inconclusive or leans against (by the side observed), open ->
// inconclusive, with the interim, the seeds and the boundary in words.
// For an open row, `expected_last_stage` (1-based) is the stage whose seeds would reach the fixed
// design's seeds needed for the target power at the observed effect and spreads, at the family's
// alpha over its comparisons (two-sided), capped at K; K when there is no effect to show or no
// power model. It is what `replicate --dry-run` calls the expected cost; the worst case is K.
void decide_sequential_row(Row& r, const std::string& where, const SequentialOutcome& out, size_t c, const Budget& b,
                           int comparisons, double target_power, int& expected_last_stage) {
  const auto& d = out.decisions[c];
  const SequentialDesign& q = *b.sequential;
  const int interims = d.decided_at >= 0 ? d.decided_at + 1 : out.interims_run;
  const int seeds = interims * q.n;
  std::vector<uint64_t> used;
  if (const GridBlock* block = b.block_of(r.phrase_group, r.better_env))
    for (int k = 0; k < interims; ++k)
      for (uint64_t s : b.stage_seeds(*block, k)) used.push_back(s);
  const double boundary = interims > 0 ? out.boundaries[size_t(interims - 1)] : INFINITY;
  auto g3 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return std::string(buf);
  };
  const std::string test = cat("AdaStop at interim ", interims, " of ", q.K, " (", seeds, " seeds per group: ",
                               seed_range(used), "), statistic ", g3(d.statistic), " against boundary ",
                               std::isfinite(boundary) ? g3(boundary) : std::string("none yet"), "; alpha ",
                               fmt_computed(out.alpha), " over ", comparisons, " comparisons");
  const double diff = r.doc.effect ? r.doc.effect->mean_difference.value_or(0.0) : 0.0;
  const std::string observed =
      diff == 0 ? cat("equal means ", where)
                : cat(diff > 0 ? r.subject + " " + r.claimed : r.opposite_subject + " " + r.opposite, " ", where);
  r.doc.adastop = AdaStopRecord{stats::adastop_decision_text(d.decision),
                                interims,
                                q.K,
                                seeds,
                                used,
                                d.statistic,
                                boundary,  // written as null when there is none yet
                                out.scale[c],
                                out.alpha,
                                comparisons,
                                std::nullopt};
  r.doc.test = "adastop";
  r.sequential = true;
  switch (d.decision) {
    case stats::AdaStopDecision::larger:
      r.doc.verdict = Verdict::reproduced;
      r.doc.reason = cat(r.subject, " significantly ", r.claimed, " ", where, " (", test, ")");
      return;
    case stats::AdaStopDecision::smaller:
      r.doc.verdict = Verdict::not_reproduced;
      r.doc.reason = cat(r.opposite_subject, " significantly ", r.opposite, " ", where, " (", test, ")");
      return;
    case stats::AdaStopDecision::equal:
      // Leans against only when the opposite side was observed (not for a difference of exactly 0).
      r.doc.verdict = diff < 0 ? Verdict::leans_against : Verdict::inconclusive;
      r.doc.reason = cat("no difference found by the last interim; observed: ", observed, " (", test, ")");
      return;
    case stats::AdaStopDecision::open: {
      expected_last_stage = q.K;
      const double effect = std::fabs(r.difference);
      if (r.has_power && effect > 0) {
        const auto need = stats::seeds_needed(effect, r.std_x, r.std_y, out.alpha / comparisons / 2, target_power);
        if (need.reached)
          expected_last_stage = std::clamp((need.seeds + q.n - 1) / q.n, out.interims_run + 1, q.K);
      }
      r.doc.adastop->expected_last_stage = expected_last_stage;
      r.doc.verdict = Verdict::inconclusive;
      r.doc.reason = cat("open after ", out.interims_run, " of ", q.K, " interims",
                     out.waiting.empty() ? std::string() : cat(" (", out.waiting, ")"), "; observed: ", observed, " (",
                     test, ")");
      return;
    }
  }
}

// The claim as read from the reference file, as claims.json repeats it.
ClaimResult claim_header(const Claim& c) {
  ClaimResult j;
  j.id = c.id;
  j.says = c.says;
  j.where = c.where;
  j.kind = c.kind;
  j.budgets = c.budgets;
  j.note = c.note;
  j.metric = c.metric;
  j.column = c.column;  // the diagnostic column mean_q / loss_variance read
  j.window = c.window;
  j.test = c.test;
  j.direction = c.direction;
  j.envs = c.envs;
  if (c.kind != ClaimKind::count) j.require = c.require;
  j.groups = c.groups();
  if (c.kind == ClaimKind::analytic) j.check = c.check;
  j.margin = c.margin;
  j.margin_per_env = c.margins;
  j.margin_rel = c.margin_rel;
  j.at_least = c.at_least;
  j.at_most = c.at_most;
  j.evidence = c.kind == ClaimKind::analytic ? Evidence::check : Evidence::empirical;
  return j;
}

}  // namespace

RunOrigin run_origin(const RunRecord& run) {
  RunOrigin o;
  o.hash = run.hash;
  o.commit = run.git_commit;
  const auto config = run.dir / "config.json";
  std::error_code ec;
  if (!std::filesystem::exists(config, ec)) return o;
  try {
    const json j = json::parse(read_file(config));
    o.commit = j.value("/build/git_commit"_json_pointer, o.commit);
    o.dirty = j.value("/build/git_dirty"_json_pointer, false);
    o.imported = j.value("/imported/provenance"_json_pointer, std::string());
  } catch (const std::exception&) {
    // An unreadable config leaves the commit unknown; the run's own status says why elsewhere.
  }
  return o;
}

Provenance provenance_of(const std::vector<RunOrigin>& origins) {
  std::map<std::pair<std::string, bool>, std::set<std::string>> runs_by_build;
  std::map<std::string, std::set<std::string>> imported_by_source;  // published curves: no build made them
  for (const auto& o : origins) {
    if (!o.imported.empty()) imported_by_source[o.imported].insert(o.hash);
    else runs_by_build[{o.commit, o.dirty}].insert(o.hash);
  }
  Provenance p;
  for (const auto& [source, hashes] : imported_by_source) p.imported.push_back({source, static_cast<int>(hashes.size())});
  std::set<std::string> commits;
  int dirty_runs = 0, unknown_runs = 0, total = 0;
  for (const auto& [build, hashes] : runs_by_build) {
    const int n = static_cast<int>(hashes.size());
    p.run_builds.push_back({build.first, build.second, n});
    total += n;
    if (build.first.empty()) unknown_runs += n;
    else commits.insert(build.first);
    if (build.second) dirty_runs += n;
  }
  std::vector<std::string>& warnings = p.warnings;
  if (commits.size() > 1)
    warnings.push_back(cat("the runs were made by ", commits.size(), " different commits (run folders are keyed by "
                           "spec, not by code version, so finished runs are reused across commits)"));
  if (dirty_runs > 0)
    warnings.push_back(cat(dirty_runs, " of ", total, " runs were built from a tree with uncommitted changes, so no "
                           "commit reproduces them exactly"));
  if (unknown_runs > 0) warnings.push_back(cat(unknown_runs, " of ", total, " runs record no commit"));
  p.analysis_commit = build::git_commit();
  p.analysis_dirty = build::git_dirty();
  p.runs = total;
  p.single_clean_commit = commits.size() <= 1 && dirty_runs == 0 && unknown_runs == 0;
  return p;
}

SampleSource samples_from_runs(const RunIndex& runs) {
  return [&runs](const std::string& group, const std::string& env, const MetricSpec& m) {
    GroupSample s;
    for (const RunRecord* r : runs.select(group, env)) {
      if (r->status != "complete") {
        s.excluded.push_back({r->seed, r->status, r->message});
        continue;
      }
      try {
        MetricSpec spec = m;
        spec.total_steps = r->planned_steps;
        const double v = run_metric(read_curve(r->dir / metric_file(spec.metric)), spec);
        if (!std::isfinite(v)) throw Error("metric is not finite");
        s.seeds.push_back(r->seed);
        s.values.push_back(v);
        s.origins.push_back(run_origin(*r));
      } catch (const std::exception& e) {
        s.excluded.push_back({r->seed, "unusable", e.what()});
      }
    }
    return s;
  };
}

ClaimsDocument evaluate_claims(const Reference& ref, const EvaluationContext& ctx) {
  std::vector<Evaluated> all;
  // A budget `like` another is decided as that one (its claims, its exclusions).
  const std::string claims_budget_name =
      ref.has_budget(ctx.budget) ? ref.budget(ctx.budget).claims_budget() : ctx.budget;
  // Every run a sample was drawn from, for the provenance block.
  std::vector<RunOrigin> origins;
  const SampleSource recording = [&](const std::string& group, const std::string& env, const MetricSpec& m) {
    GroupSample s = ctx.samples(group, env, m);
    origins.insert(origins.end(), s.origins.begin(), s.origins.end());
    return s;
  };
  for (const auto& c : ref.claims) {
    Evaluated e;
    e.claim = &c;
    e.doc = claim_header(c);
    std::vector<std::string> missing;
    if (c.not_evaluated.empty())
      for (const auto& g : c.groups()) {
        const std::string& algo = ref.group(g).algo;
        if (!ctx.has_algo(algo) && std::find(missing.begin(), missing.end(), algo) == missing.end())
          missing.push_back(algo);
      }
    const std::string& as_budget = claims_budget_name;
    const bool listed = std::find(c.budgets.begin(), c.budgets.end(), as_budget) != c.budgets.end() ||
                        std::find(c.budgets.begin(), c.budgets.end(), ctx.budget) != c.budgets.end();
    if (!c.not_evaluated.empty()) {
      e.fixed_verdict = Verdict::not_evaluated;
      e.fixed_reason = c.not_evaluated;
    } else if (!missing.empty()) {
      e.fixed_reason = cat(missing.size() == 1 ? "algorithm " : "algorithms ", join(missing), " not implemented yet");
      e.fixed_verdict = Verdict::not_evaluated;
    } else if (c.kind == ClaimKind::analytic) {
      if (!c.budgets.empty() && !listed) {
        e.fixed_verdict = Verdict::not_at_budget;
        e.fixed_reason = cat("the claim lists budgets ", join(c.budgets));
      } else {
        std::optional<json> result;
        try {
          result = ctx.checks ? ctx.checks(c.check) : std::nullopt;
          if (!result) {
            e.fixed_reason = cat("check ", c.check, " is not available");
            e.fixed_verdict = Verdict::not_evaluated;
          } else {
            e.doc.check_result = read_check_record(*result);
            const bool pass = e.doc.check_result->pass;
            e.fixed_verdict = pass ? Verdict::check_passes : Verdict::check_fails;
            int parts = 0, passed = 0;
            for (const auto& part : e.doc.check_result->parts) ++parts, passed += part.pass;
            e.fixed_reason = cat("check ", c.check, pass ? " passes" : " fails", " (", passed, " of ", parts, " parts)");
          }
        } catch (const std::exception& ex) {
          e.fixed_reason = cat("check ", c.check, " could not run: ", ex.what());
          e.fixed_verdict = Verdict::not_evaluated;
        }
      }
    } else {
      e.rows = rows_of(ref, c, recording);
      e.decidable = listed;
      if (!listed) {
        e.fixed_verdict = Verdict::not_at_budget;
        e.fixed_reason = cat("budget ", ctx.budget, " cannot decide it (decidable at: ", join(c.budgets), ")");
      }
    }
    all.push_back(std::move(e));
  }

  // Rows that this budget does not test, by a rule written before the runs (the claim's `exclude`):
  // computed and shown, left out of the Holm families.
  for (auto& e : all)
    if (e.decidable)
      for (auto& r : e.rows)
        for (const auto& x : e.claim->exclusions)
          if (x.covers(claims_budget_name, r.doc.env, r.other_group)) r.excluded = &x;

  // A sequential budget: the comparison rows (one comparison per distinct key) go to AdaStop, the
  // others to the fixed-sample Holm families; alpha is split by their numbers (SCHEMA.md).
  std::vector<SequentialComparison> comparisons;
  std::map<std::string, size_t> comparison_of;
  if (ctx.sequential)
    for (auto& e : all)
      if (e.decidable)
        for (auto& r : e.rows)
          if (r.comparison && !r.excluded) {
            const auto [it, fresh] = comparison_of.insert({r.comparison_key, comparisons.size()});
            if (fresh)
              comparisons.push_back({r.phrase_group, r.other_group, r.better_env, r.worse_env, r.x_by_seed, r.y_by_seed});
          }

  // Holm over every usable row of every decidable claim (at a sequential budget: every row that
  // AdaStop does not decide), once for the claimed directions and once for the opposite ones.
  std::vector<Row*> claim_rows, opp_rows;
  for (auto& e : all)
    if (e.decidable)
      for (auto& r : e.rows)
        if (r.usable && !r.excluded && !(ctx.sequential && r.comparison)) {
          if (std::isfinite(r.p_claim)) claim_rows.push_back(&r);
          if (std::isfinite(r.p_opp)) opp_rows.push_back(&r);
        }
  auto adjust = [](std::vector<Row*>& rows, bool claimed) {
    std::vector<double> p;
    for (Row* r : rows) p.push_back(claimed ? r->p_claim : r->p_opp);
    const auto adj = stats::holm_adjust(p);
    for (size_t i = 0; i < rows.size(); ++i) (claimed ? rows[i]->doc.p_adjusted : rows[i]->doc.p_opposite_adjusted) = adj[i];
  };
  adjust(claim_rows, true);
  adjust(opp_rows, false);
  const int family = static_cast<int>(std::max(claim_rows.size(), opp_rows.size()));
  double alpha_fixed = ref.stats.alpha;
  SequentialRecord sequential_doc;
  std::optional<SequentialOutcome> seq;
  if (ctx.sequential) {
    // The split is fixed by the claims and the budget, not by which runs happen to be usable: C
    // distinct comparisons, O other tested rows.
    size_t O = 0;
    for (const auto& e : all)
      if (e.decidable)
        for (const auto& r : e.rows) O += !r.excluded && !r.comparison;
    const size_t C = comparisons.size();
    const double alpha_seq = C + O > 0 ? ref.stats.alpha * double(C) / double(C + O) : ref.stats.alpha;
    alpha_fixed = ref.stats.alpha - alpha_seq;
    seq = decide_sequentially(*ctx.sequential, alpha_seq, comparisons);
    const SequentialDesign& q = *ctx.sequential->sequential;
    SequentialRecord& r = sequential_doc;
    r.n = q.n;
    r.K = q.K;
    r.spending = q.spending;
    r.permutations = q.permutations;
    r.seed = q.seed;
    r.boundary = "two-sided";
    r.comparisons = C;
    r.alpha_comparisons = alpha_seq;
    r.alpha_other_rows = alpha_fixed;
    r.other_rows = O;
    r.interims_run = seq->interims_run;
    r.done = seq->done;
    r.boundaries = seq->boundaries;
    r.level_spent = seq->level_spent;
    r.next_stage = seq->next_stage;
    r.waiting = seq->waiting;
    r.open_pairs.assign(seq->open_pairs.begin(), seq->open_pairs.end());
  }

  std::map<std::pair<std::string, std::string>, int> expected_last;  // open pairs: expected last stage
  ClaimsDocument result;
  // Empirical claims and implementation checks are counted apart: a passing check is not a
  // reproduced claim. Rows are counted too: how many of the tested comparisons were decided.
  std::map<Verdict, int> empirical, checks;
  int rows_tested = 0, rows_decided = 0;
  for (auto& e : all) {
    for (auto& r : e.rows) {
      if (e.decidable && r.excluded) {
        r.doc.verdict = Verdict::not_at_budget;
        r.doc.reason = cat("not tested at this budget by rule ", r.excluded->rule, " (SCHEMA.md): ", r.excluded->reason);
        r.doc.excluded_by = ExclusionRecord{r.excluded->rule, r.excluded->reason};
      } else if (e.decidable && seq && r.comparison) {
        const std::string& env = r.doc.env;
        const std::string phrase = metric_phrase(ref, *e.claim, ctx.budget, r.phrase_group, env);
        r.doc.p_adjusted.reset();
        r.doc.p_opposite_adjusted.reset();
        int last = 0;
        decide_sequential_row(r, r.doc.versus_env ? cat("in ", phrase) : cat("on ", env, " in ", phrase), *seq,
                              comparison_of.at(r.comparison_key), *ctx.sequential, static_cast<int>(comparisons.size()),
                              ref.stats.target_power, last);
        for (const auto& pair : {std::make_pair(r.phrase_group, r.better_env), std::make_pair(r.other_group, r.worse_env)})
          if (last > 0) expected_last[pair] = std::max(expected_last[pair], last);
        ++rows_tested;
        rows_decided += is_decided(r.doc.verdict);
      } else if (e.decidable) {
        r.doc.p = r.p_claim;  // null in the file when not finite
        r.doc.p_opposite = r.p_opp;
        r.doc.family_size = family;
        const std::string& env = r.doc.env;
        const std::string phrase = metric_phrase(ref, *e.claim, ctx.budget, r.phrase_group, env);
        decide_row(r, r.doc.versus_env ? cat("in ", phrase) : cat("on ", env, " in ", phrase),
                   alpha_fixed, family, ref.stats.target_power);
        // The paper's one rule for margins, tolerances and bounds, on every line that uses one.
        if (!ref.stats.margin_rule.empty() && (r.doc.margin || r.doc.tolerance || r.doc.bound))
          r.doc.reason += cat(" [margin rule: ", ref.stats.margin_rule, "]");
        ++rows_tested;
        rows_decided += is_decided(r.doc.verdict);
      } else {
        // Not tested at this budget: the measured values only, no p-values (they would read like
        // evidence for or against a claim that this budget cannot decide).
        r.doc.p_adjusted.reset();
        r.doc.p_opposite_adjusted.reset();
        r.doc.verdict = *e.fixed_verdict;
        r.doc.reason = r.usable ? "measured values shown; not tested at this budget" : r.unusable_reason;
      }
    }
    Verdict verdict = e.fixed_verdict.value_or(Verdict::inconclusive);
    std::string reason = e.fixed_reason;
    if (e.decidable) {
      std::vector<Row> tested;
      std::vector<std::string> exclusions;
      for (const auto& r : e.rows) {
        if (!r.excluded) tested.push_back(r);
        else exclusions.push_back(cat(row_name(r), " (", r.excluded->rule, ")"));
      }
      if (e.claim->kind == ClaimKind::count) {
        std::vector<EnvOutcome> per_env;
        verdict = aggregate_count(*e.claim, e.rows, reason, per_env);  // an excluded env counts as undecided
        e.doc.envs_outcome = std::move(per_env);
      } else if (tested.empty() && !e.rows.empty()) {
        verdict = Verdict::not_at_budget;
        reason = cat("every row is excluded at this budget: ", join(exclusions));
      } else {
        verdict = aggregate(tested, e.claim->require, reason);
      }
      if (!exclusions.empty() && verdict != Verdict::not_at_budget)
        reason += cat("; not tested at this budget: ", join(exclusions));
    }
    e.doc.verdict = verdict;
    e.doc.reason = reason;
    e.doc.decidable = e.decidable;
    for (auto& r : e.rows) e.doc.rows.push_back(std::move(r.doc));
    ++(e.doc.evidence == Evidence::check ? checks : empirical)[verdict];
    result.claims.push_back(std::move(e.doc));
  }
  result.paper = ref.id;
  result.title = ref.title;
  result.budget = ctx.budget;
  result.alpha = ref.stats.alpha;
  result.target_power = ref.stats.target_power;
  result.final_k = ref.stats.final_k;
  result.holm_family_size = family;
  result.rows_tested = rows_tested;
  result.rows_decided = rows_decided;
  result.commit = build::git_commit();
  result.dirty = build::git_dirty();
  result.provenance = provenance_of(origins);
  result.empirical = std::move(empirical);
  result.checks = std::move(checks);
  if (!ref.random_return.empty()) {
    result.normalization.emplace(ref.random_return, ref.normalization_source);
    result.aggregates = aggregate_summary(ref, ctx.budget, ctx.samples);
  }
  if (seq) {
    for (const auto& [pair, stage] : expected_last) sequential_doc.expected_last_stage.push_back({pair.first, pair.second, stage});
    result.sequential = std::move(sequential_doc);
    result.alpha_other_rows = alpha_fixed;
  }
  return result;
}

}  // namespace rlrepro::replicate
