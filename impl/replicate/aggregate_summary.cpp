#include "replicate/aggregate_summary.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "stats/descriptive.hpp"
#include "stats/stratified_bootstrap.hpp"

namespace rlrepro::replicate {


namespace {

IntervalEstimateRecord interval_record(const stats::IntervalEstimate& e) {
  return {e.estimate, e.low, e.high, e.resamples};
}

}  // namespace

std::vector<AggregateBlock> aggregate_summary(const Reference& ref, const std::string& budget, const SampleSource& samples,
                       int interval_resamples, int profile_resamples) {
  std::vector<AggregateBlock> out;
  if (ref.random_return.empty() || !ref.has_budget(budget)) return out;
  MetricSpec m;
  m.metric = "final_return";
  m.final_k = ref.stats.final_k;
  std::set<std::pair<std::vector<std::string>, std::vector<std::string>>> seen;
  for (const auto& block : ref.budget(budget).grid) {
    std::vector<std::string> groups, tasks;
    for (const auto& g : block.groups)
      if (!ref.group(g).is_imported()) groups.push_back(g);
    for (const auto& e : block.envs)
      if (ref.random_return.count(e)) tasks.push_back(e);
    if (groups.size() < 2 || tasks.size() < 2 || !seen.insert({groups, tasks}).second) continue;
    // Per task: every group's final returns; the upper anchor is the best group mean.
    std::vector<std::vector<std::vector<double>>> raw(groups.size(), std::vector<std::vector<double>>(tasks.size()));
    std::vector<std::string> used_tasks, left_out;
    std::vector<double> best;
    for (size_t t = 0; t < tasks.size(); ++t) {
      double top = -INFINITY;
      bool complete = true;
      for (size_t g = 0; g < groups.size(); ++g) {
        raw[g][t] = samples(groups[g], tasks[t], m).values;
        if (raw[g][t].size() < 2) complete = false;
        else top = std::max(top, stats::mean(raw[g][t]));
      }
      const double random = ref.random_return.at(tasks[t]);
      if (!complete) left_out.push_back(cat(tasks[t], " (a group has fewer than 2 runs)"));
      else if (!(top > random)) left_out.push_back(cat(tasks[t], " (no group's mean is above the random policy's)"));
      else {
        used_tasks.push_back(tasks[t]);
        best.push_back(top);
      }
    }
    AggregateBlock entry{groups, used_tasks, left_out, "final_return", "", {}, {}, {}};
    if (used_tasks.size() < 2) {
      entry.skipped = "fewer than two tasks with runs of every group above the random policy";
      out.push_back(std::move(entry));
      continue;
    }
    std::vector<stats::TaskScores> scores(groups.size());
    for (size_t t = 0, u = 0; t < tasks.size(); ++t) {
      if (u >= used_tasks.size() || used_tasks[u] != tasks[t]) continue;
      const double random = ref.random_return.at(tasks[t]), span = best[u] - random;
      entry.anchors.push_back({tasks[t], random, best[u]});
      for (size_t g = 0; g < groups.size(); ++g) {
        std::vector<double> v;
        for (double x : raw[g][t]) v.push_back((x - random) / span);
        scores[g].push_back(std::move(v));
      }
      ++u;
    }
    std::vector<double> taus;
    for (int i = 0; i <= 25; ++i) taus.push_back(0.05 * i);
    for (size_t g = 0; g < groups.size(); ++g) {
      Rng rng(0);
      const auto iqm = stats::iqm_with_ci(scores[g], rng, interval_resamples);
      const auto mean = stats::stratified_bootstrap_ci(scores[g], stats::aggregate_mean, rng, interval_resamples);
      const auto profile = stats::performance_profile_with_ci(scores[g], taus, rng, profile_resamples);
      entry.per_group.push_back({groups[g], ref.group(groups[g]).label, interval_record(iqm), interval_record(mean),
                                 profile.taus, profile.fraction, profile.low, profile.high});
    }
    // Probability of improvement for the paper's headline pairs: compare claims on final_return.
    std::set<std::pair<std::string, std::string>> pairs;
    for (const auto& c : ref.claims) {
      if (c.kind != ClaimKind::compare || c.metric != "final_return" || !c.not_evaluated.empty() ||
          c.direction == Direction::lower || !c.versus_envs.empty())
        continue;
      std::vector<std::pair<std::string, std::string>> cp = c.pairs;
      for (const auto& w : c.worse) cp.push_back({c.better, w});
      for (const auto& p : cp) pairs.insert(p);
    }
    for (const auto& [a, b] : pairs) {
      const auto ia = std::find(groups.begin(), groups.end(), a), ib = std::find(groups.begin(), groups.end(), b);
      if (ia == groups.end() || ib == groups.end()) continue;
      Rng rng(0);
      const auto p = stats::probability_of_improvement_with_ci(scores[static_cast<size_t>(ia - groups.begin())],
                                                               scores[static_cast<size_t>(ib - groups.begin())], rng,
                                                               interval_resamples);
      entry.probability_of_improvement.push_back({a, b, interval_record(p)});
    }
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace rlrepro::replicate
