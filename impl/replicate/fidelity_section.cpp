#include "replicate/fidelity_section.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace rlrepro::replicate {

std::string fidelity_section(const Reference& paper, const std::optional<ClaimsDocument>& baselines,
                             const std::string& source) {
  std::ostringstream md;
  md << "\n## Baseline fidelity\n\n";
  if (paper.id == "baselines") return "";
  // The baselines target's rows by algorithm: (claim id, env, window, verdict, why).
  struct Row {
    std::string claim, env, window, verdict, reason;
  };
  std::map<std::string, std::vector<Row>> by_algo;
  if (baselines)
    for (const auto& c : baselines->claims) {
      if (c.metric != "window_return") continue;
      const std::string window = c.window ? cat(c.window->first / 1000, "k-", c.window->second / 1000, "k") : "?";
      for (const auto& r : c.rows)
        by_algo[r.first ? r.first->algo : std::string()].push_back({c.id, r.env, window, verdict_text(r.verdict), r.reason});
    }
  if (!baselines) {
    md << "Not checked here: " << source << ". `make replicate PAPER=baselines` runs the fidelity target "
       << "(reference/baselines.toml).\n";
    return md.str();
  }
  md << "From `" << source << "` (budget " << baselines->budget
     << "): our implementation of each algorithm, run with a published source's own protocol, against that "
        "source's learning curve (reference/baselines.toml). It checks the implementation, not this paper's "
        "settings of the group.\n\n";
  md << "| group | algorithm | fidelity rows (task, window: verdict) |\n|---|---|---|\n";
  for (const auto& g : paper.groups) {
    if (g.is_imported()) continue;
    md << "| " << g.name << " | " << g.algo << " | ";
    const auto it = by_algo.find(g.algo);
    if (it == by_algo.end()) {
      md << "not checked: the fidelity target has no published curve of " << g.algo << " |\n";
      continue;
    }
    // The rows on the tasks this paper runs the group on; elsewhere only the counts of verdicts.
    std::set<std::string> tasks;
    for (const auto& b : paper.budgets)
      for (const auto& blk : b.grid)
        if (std::find(blk.groups.begin(), blk.groups.end(), g.name) != blk.groups.end())
          tasks.insert(blk.envs.begin(), blk.envs.end());
    std::vector<std::string> cells;
    std::map<std::string, int> elsewhere;
    for (const auto& r : it->second) {
      if (tasks.count(r.env)) cells.push_back(cat(r.env, ", ", r.window, ": ", r.verdict));
      else ++elsewhere[r.verdict];
    }
    if (!elsewhere.empty()) {
      std::vector<std::string> counts;
      for (const auto& [v, n] : elsewhere) counts.push_back(cat(n, " ", v));
      cells.push_back(cat(cells.empty() ? "no row on this paper's tasks; " : "", "on the target's other tasks: ", join(counts, ", ")));
    }
    md << join(cells, "; ") << " |\n";
  }
  return md.str();
}

}  // namespace rlrepro::replicate
