#include "replicate/aggregate_section.hpp"

#include <cstdio>
#include <sstream>

#include "core/error.hpp"

namespace rlrepro::replicate {

namespace {

std::string interval(const IntervalEstimateRecord& e) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.3f [%.3f, %.3f]", e.estimate, e.low, e.high);
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::string aggregate_section(const ClaimsDocument& c) {
  if (!c.aggregates) return "";
  std::ostringstream md;
  md << "\n## Aggregate performance across tasks\n\n"
     << "rliable's summaries (Agarwal et al. 2021), descriptive only: the claims above are decided per task, as the "
        "paper states them. Final returns (mean of the last "
     << c.final_k
     << " evaluations) are normalised per task as (x - random) / (best - random): *random* is the random policy's "
        "return (measured with `"
     << (c.normalization ? c.normalization->second : std::string("?"))
     << "`), *best* the highest group mean on that task among the groups shown, at this budget (so 1 is the best "
        "group's mean). Interquartile mean (IQM, all runs of all tasks pooled) and mean over tasks with 95% "
        "stratified-bootstrap percentile intervals (50,000 resamples; runs resampled within each task); performance "
        "profiles (fraction of runs above each normalised score, 2,000 resamples) in the figures.\n";
  const std::vector<AggregateBlock>& aggregates = *c.aggregates;
  if (aggregates.empty()) md << "\nNo grid block has two tasks with random-policy returns and two groups.\n";
  for (const auto& a : aggregates) {
    md << "\n**" << join(a.groups, ", ") << " on " << join(a.tasks, ", ") << "**";
    if (!a.left_out.empty()) md << " (left out: " << join(a.left_out, "; ") << ")";
    md << "\n\n";
    if (!a.skipped.empty()) {
      md << "Not summarised: " << a.skipped << ".\n";
      continue;
    }
    md << "| task | random | best group mean |\n|---|---|---|\n";
    for (const auto& t : a.anchors) md << "| " << t.task << " | " << num(t.random) << " | " << num(t.best) << " |\n";
    md << "\n| group | IQM [95% CI] | mean [95% CI] |\n|---|---|---|\n";
    for (const auto& g : a.per_group) md << "| " << g.label << " | " << interval(g.iqm) << " | " << interval(g.mean) << " |\n";
    if (!a.probability_of_improvement.empty()) {
      md << "\n| P(better > worse), the paper's compare pairs | estimate [95% CI] |\n|---|---|\n";
      for (const auto& p : a.probability_of_improvement)
        md << "| " << p.better << " > " << p.worse << " | " << interval(p.poi) << " |\n";
    }
  }
  return md.str();
}

}  // namespace rlrepro::replicate
