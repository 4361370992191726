#include "replicate/report_writer.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "replicate/aggregate_section.hpp"
#include "replicate/fidelity_section.hpp"
#include "execute/cost_model.hpp"
#include "replicate/verdict.hpp"

namespace rlrepro::replicate {

using json = nlohmann::json;

namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  char buf[48];
  if (!std::isfinite(v)) return "n/a";
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e6 || a < 1e-3)) std::snprintf(buf, sizeof buf, "%.3g", v);
  else if (a >= 100) std::snprintf(buf, sizeof buf, "%.1f", v);
  else std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A p-value, or "n/a" when there is none (absent, or null in the file).
std::string pval(const std::optional<double>& p) {
  if (!p || std::isnan(*p)) return "n/a";
  const double v = *p;
  char buf[32];
  if (v < 1e-4) std::snprintf(buf, sizeof buf, "%.1e", v);
  else std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

// Table cells must not break the Markdown table.
std::string cell(std::string s) {
  for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  for (auto& c : s)
    if (c == '\n') c = ' ';
  return s;
}

std::string test_name(const std::string& t) {
  if (t == "welch_one_sided") return "Welch one-sided";
  if (t == "mann_whitney") return "Mann-Whitney one-sided";
  if (t == "ci_contains") return "95% t-interval contains value";
  if (t == "equivalence") return "equivalence (TOST)";
  if (t == "t_one_sample") return "one-sample t, one-sided";
  if (t == "check") return "analytic check";
  if (t == "bootstrap_range") return "bootstrap of the range difference, one-sided";
  if (t == "tost") return "equivalence, two one-sided Welch tests (TOST)";
  if (t == "noninferiority") return "non-inferiority, one-sided Welch test at -margin";
  return t;
}

// A verdict as the report shows it: the decided ones in bold.
std::string verdict_cell(Verdict v) {
  const std::string text = verdict_text(v);
  return is_decided(v) ? "**" + text + "**" : text;
}

bool is_check_claim(const ClaimResult& claim) {
  return claim.evidence == Evidence::check || claim.kind == ClaimKind::analytic;
}

std::string measured_cell(const ClaimRow& row) {
  if (row.stable) {
    std::string s = "range " + num(row.range_sensitive.value_or(kNaNd)) + " (";
    bool first = true;
    for (const auto& g : row.sensitive.value_or(std::vector<Measurement>{})) {
      s += (first ? "" : "; ") + format_measurement(g);
      first = false;
    }
    s += ") vs range " + num(row.range_stable.value_or(kNaNd)) + " (";
    first = true;
    for (const auto& g : *row.stable) {
      s += (first ? "" : "; ") + format_measurement(g);
      first = false;
    }
    return s + ")";
  }
  if (row.better && row.worse) return format_measurement(*row.better) + "; " + format_measurement(*row.worse);
  if (row.first && row.second) {
    std::string s = cat(format_measurement(*row.first), "; ", format_measurement(*row.second));
    if (row.margin)
      s = row.test == "noninferiority" ? cat(s, "; margin -", num(*row.margin), " (one-sided)")
                                       : cat(s, "; margin ±", num(*row.margin));
    if (row.effect && row.effect->ci_1m2alpha)
      s = cat(s, "; difference ", num(row.effect->mean_difference.value_or(kNaNd)), ", 90% CI [",
              num(row.effect->ci_1m2alpha->low), ", ", num(row.effect->ci_1m2alpha->high), "]");
    return s;
  }
  if (row.sample) return format_measurement(*row.sample);
  return "—";
}

// Three significant digits, for statistics and boundaries.
std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Sequential budgets: the design, each interim's boundary, and how many comparison rows each
// interim decided with how many seeds.
std::string sequential_section(const ClaimsDocument& c) {
  const SequentialRecord& q = *c.sequential;
  std::ostringstream md;
  const int n = q.n, K = q.K;
  md << "\n## Sequential design\n\n"
     << "Stages of " << n << " seeds per group, at most " << K << " (up to " << n * K << " seeds per group); after each "
     << "stage AdaStop (Mathieu et al. 2023; `impl/stats/adastop.hpp`) tests every comparison still open, and the next "
     << "stage runs new seeds only for the (group, env) pairs of the comparisons still open. " << q.comparisons
     << " distinct comparisons form one family at alpha " << fmt_g(q.alpha_comparisons) << " ("
     << q.spending << " spending over the interims, " << q.permutations
     << " permutations when they are not enumerated, seed " << q.seed
     << "); at each interim each comparison's statistic is divided by the standard deviation of all its scores so far "
        "(both groups pooled), so the boundary is in those units.\n\n";
  std::map<int, int> decided_at, rows_at;
  int open = 0;
  for (const auto& cl : c.claims)
    for (const auto& r : cl.rows) {
      if (!r.adastop) continue;
      const AdaStopRecord& a = *r.adastop;
      if (a.decision == "continue") ++open;
      else ++rows_at[a.interim], decided_at[a.interim] += a.decision != "equal";
    }
  md << "| interim | seeds per group | boundary | comparison rows settled here | of them decided (larger or smaller) |\n"
        "|---|---|---|---|---|\n";
  const auto& b = q.boundaries;
  for (size_t k = 0; k < b.size(); ++k) {
    const int i = static_cast<int>(k) + 1;
    md << "| " << i << " | " << i * n << " | " << (std::isfinite(b[k]) ? fmt_g(b[k]) : std::string("none"))
       << " | " << rows_at[i] << " | " << decided_at[i] << " |\n";
  }
  md << "\n" << q.interims_run << " of " << K << " interims run"
     << (q.done ? "; every comparison is settled." : cat("; ", open, " comparison rows still open."));
  if (!q.waiting.empty()) md << " " << q.waiting << ".";
  md << " \"Equal\" (no difference found by the last interim) settles a row without deciding it.\n";
  return md.str();
}

// The test and both directions' p-values: claimed direction and opposite, each Holm-adjusted
// (raw in brackets), and the family size. Rows of claims not tested at this budget show none.
std::string test_cell(const ClaimRow& row, bool decidable) {
  if (row.adastop) {
    // Sequential budgets: the comparison's AdaStop decision, the interim and the seeds it used.
    const AdaStopRecord& a = *row.adastop;
    return cat("AdaStop: ", a.decision, " at interim ", a.interim, " of ", a.of, " (", a.seeds_per_group,
               " seeds per group); statistic ", fmt_g(a.statistic), ", boundary ",
               std::isfinite(a.boundary) ? fmt_g(a.boundary) : std::string("none"));
  }
  std::string out = test_name(row.test);
  if (!decidable) return out + " (not tested at this budget)";
  const bool claimed = row.p && !std::isnan(*row.p), opposite = row.p_opposite && !std::isnan(*row.p_opposite);
  if (claimed) out += cat("; claimed: Holm p = ", pval(row.p_adjusted), " (raw ", pval(row.p), ")");
  if (opposite) out += cat("; opposite: Holm p = ", pval(row.p_opposite_adjusted), " (raw ", pval(row.p_opposite), ")");
  if ((claimed || opposite) && row.family_size) out += cat("; family ", *row.family_size);
  return out;
}

std::string says_cell(const ClaimResult& claim, const ClaimRow& row, bool first) {
  // Built with cat(): GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+.
  std::string s = row.label;
  if (!claim.metric.empty()) s = cat(s, " (", claim.metric, ")");
  if (first) s = cat("\"", claim.says, "\" (", claim.where, "): ", s);
  return s;
}

// A commit in 12 characters; "unknown" when none was recorded (empty).
std::string short_commit(const std::string& commit) {
  if (commit.empty()) return "unknown";
  return commit.substr(0, std::min<size_t>(commit.size(), 12));
}

std::string build_text(const std::string& commit, bool dirty) {
  return cat("`", short_commit(commit), "`", dirty ? " (dirty: uncommitted changes)" : "");
}

// Which code made the runs, analysed them and wrote this page. A run's hash leaves the code version
// out (finished runs are reused across commits), so the page says when its numbers mix builds.
std::string provenance_section(const ClaimsDocument& claims, const ReportInputs& in) {
  std::ostringstream md;
  md << "## Provenance\n\n";
  const std::optional<Provenance>& p = claims.provenance;
  const std::string analysed = p ? p->analysis_commit : claims.commit;
  const bool analysis_dirty = p ? p->analysis_dirty : claims.dirty;
  std::vector<std::string> warnings;
  md << "| what | commit | runs |\n|---|---|---|\n";
  std::set<std::string> run_commits;
  if (p) {
    for (const auto& b : p->run_builds) {
      // The runs the verdicts drew samples from; a group run only for the figures is counted in Runs below.
      md << "| runs read by the verdicts | " << build_text(b.commit, b.dirty) << " | " << b.runs << " |\n";
      if (!b.commit.empty()) run_commits.insert(b.commit);
    }
    // Published curves read into run folders (groups with `imported` files): no build of ours made them.
    for (const auto& i : p->imported) md << "| published curves (read, never trained) | " << i.source << " | " << i.runs << " |\n";
    warnings = p->warnings;
  } else {
    warnings.push_back("claims.json has no provenance block (written by an older rlrepro); the runs' commits are unknown");
  }
  md << "| analysis (`rlrepro analyze`) | " << build_text(analysed, analysis_dirty) << " | |\n";
  md << "| this report (`rlrepro report`) | " << build_text(in.report_commit, in.report_dirty) << " | |\n\n";
  if (analysis_dirty) warnings.push_back("the analysis ran on a build with uncommitted changes");
  if (in.report_dirty) warnings.push_back("this report was written by a build with uncommitted changes");
  if (!analysed.empty() && in.report_commit != analysed)
    warnings.push_back("this report was written by another commit than the one that analysed the runs");
  if (!warnings.empty()) {
    md << "> **Warning — mixed or uncommitted code.** ";
    for (size_t i = 0; i < warnings.size(); ++i) md << (i ? "; " : "") << warnings[i];
    md << ". Run folders are keyed by their spec, not by the code version, so finished runs are reused "
          "across commits; to get numbers from one clean commit, delete `runs/"
       << claims.paper << "/` and rerun at that commit.\n\n";
  } else if (run_commits.empty()) {
    md << "No run was read (nothing measured at this budget yet).\n\n";
  } else if (*run_commits.begin() != analysed) {
    md << "Every run comes from the one clean commit above; a later clean commit analysed them (from the run "
          "folders or their archive) and wrote this report.\n\n";
  } else {
    md << "Every run, the analysis and this report come from the one clean commit above.\n\n";
  }
  return md.str();
}

// One index cell: the builds behind a results file's runs, with a warning mark when mixed or dirty.
std::string runs_made_by(const ClaimsDocument& claims) {
  if (!claims.provenance) return "unknown";
  const Provenance& p = *claims.provenance;
  std::vector<std::string> builds;
  for (const auto& b : p.run_builds)
    builds.push_back(cat("`", short_commit(b.commit), "`", b.dirty ? " dirty" : "", " (", b.runs, ")"));
  if (builds.empty()) return "no runs";
  return cat(p.single_clean_commit ? "" : "**mixed or dirty:** ", join(builds, ", "));
}

}  // namespace

std::string format_measurement(const Measurement& s) {
  const std::string& who = s.group;
  const size_t n = s.samples.size();
  std::string out = who.empty() ? "" : who + " ";
  if (n == 0) out += "no usable runs";
  else if (s.ci95) {
    const double lo = s.ci95->low, hi = s.ci95->high;
    out += num(s.mean.value_or(kNaNd)) + " ± " + num((hi - lo) / 2) + " (" + std::to_string(n) + ")";
  } else {
    out += num(s.mean.value_or(kNaNd)) + " (" + std::to_string(n) + ")";
  }
  // Runs not made yet are not failures; say which is which.
  size_t not_run = 0, left_out = 0;
  for (const auto& e : s.excluded) (e.status == "missing" ? not_run : left_out) += 1;
  if (left_out) out += ", " + std::to_string(left_out) + " run(s) left out";
  if (not_run) out += ", " + std::to_string(not_run) + " not run yet";
  return out;
}

namespace {

// The title, the budget and where the report comes from.
std::string header_section(const Reference& ref, const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  const std::string& budget = c.budget;
  std::ostringstream md;
  md << "# " << ref.title << "\n\n";
  md << "Replication report for `" << ref.id << "` at budget **" << budget << "**";
  const Budget* b = ref.has_budget(budget) ? &ref.budget(budget) : nullptr;
  if (b && !b->description.empty()) md << " (" << b->description << ")";
  md << ". Generated by `rlrepro report` from `results/" << ref.id << "/" << budget
     << "/claims.json`, analysed at commit `" << c.commit << "`"
     << (c.dirty ? " (uncommitted changes)" : "") << ". Every number below was measured at this budget;"
     << (ref.seed_file.empty() ? std::string(" this target has no paper: its claims hold our runs against the published curves of the groups below.")
                               : " the paper's text is `" + ref.seed_file + "`.")
     << "\n\n";
  return md.str();
}

// Verdict counts and one line per claim: empirical claims (decided from runs) first, the implementation
// checks apart.
std::string verdicts_section(const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  std::ostringstream md;
  const std::vector<Verdict> empirical_order = {Verdict::reproduced,   Verdict::not_reproduced, Verdict::leans_against,
                                                Verdict::inconclusive, Verdict::not_at_budget,  Verdict::not_evaluated};
  std::map<Verdict, int> emp_counts, check_counts;
  for (const auto& cl : c.claims) ++(is_check_claim(cl) ? check_counts : emp_counts)[cl.verdict];
  md << "## Empirical verdicts\n\n";
  md << "| verdict | claims |\n|---|---|\n";
  for (Verdict v : empirical_order)
    md << "| " << verdict_text(v) << " | " << (emp_counts.count(v) ? emp_counts[v] : 0) << " |\n";
  if (c.sequential) {
    md << "\n" << c.rows_decided << " of the " << c.rows_tested
       << " tested rows are decided (reproduced or not reproduced). Family-wise alpha " << c.alpha
       << ", split by the numbers of rows (`reference/SCHEMA.md`, Sequential budgets): the comparison rows are decided by "
          "AdaStop at alpha "
       << fmt_g(c.sequential->alpha_comparisons) << " over all stages (Sequential design below), the "
       << c.sequential->other_rows << " other rows by their fixed-sample tests at alpha "
       << fmt_g(c.alpha_other_rows.value_or(0.0)) << ", Holm–Bonferroni over those with a p-value ("
       << c.holm_family_size << "); the outcomes are defined in `reference/SCHEMA.md` (Verdicts).\n\n";
  } else {
    md << "\n" << c.rows_decided << " of the " << c.rows_tested
       << " tested comparisons are decided (reproduced or not reproduced). Family-wise alpha " << c.alpha
       << ", Holm–Bonferroni over those " << c.holm_family_size
       << " comparisons, once for the claimed directions and once for the opposite ones; the outcomes are defined in "
          "`reference/SCHEMA.md` (Verdicts).\n\n";
  }
  md << "| claim | where | verdict | why |\n|---|---|---|---|\n";
  for (const auto& cl : c.claims)
    if (!is_check_claim(cl))
      md << "| " << cl.id << " | " << cell(cl.where) << " | " << verdict_cell(cl.verdict) << " | " << cell(cl.reason) << " |\n";
  if (!check_counts.empty()) {
    md << "\n## Implementation checks\n\nAnalytic computations of the theory the paper builds on (checks/), with a "
          "closed-form or brute-force answer: they test our code against the mathematics, not the paper's "
          "experiments, and are not counted as reproduced claims.\n\n";
    md << "| claim | where | outcome | why |\n|---|---|---|---|\n";
    for (const auto& cl : c.claims)
      if (is_check_claim(cl))
        md << "| " << cl.id << " | " << cell(cl.where) << " | " << verdict_cell(cl.verdict) << " | " << cell(cl.reason) << " |\n";
  }
  return md.str();
}

// Every row of every claim with the test that decided it, what it would take to decide the open rows,
// and how each claim was read.
std::string claims_section(const Reference& ref, const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  std::ostringstream md;
  md << "\n## Claims against measurements\n\n";
  md << "| claim | the paper says | we measured (mean ± 95% CI, n seeds) | test and p-values | verdict | why |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& cl : c.claims) {
    const bool decidable = cl.decidable;
    if (cl.rows.empty()) {
      if (cl.kind == ClaimKind::analytic && cl.check_result) {
        int pass = 0, total = 0;
        for (const auto& p : cl.check_result->parts) {
          ++total;
          pass += p.pass;
        }
        md << "| " << cl.id << " | \"" << cell(cl.says) << "\" (" << cell(cl.where) << ") | check `" << cl.check
           << "`: " << pass << " of " << total << " parts pass | " << test_name("check") << " | "
           << verdict_cell(cl.verdict) << " | " << cell(cl.reason) << " |\n";
      } else {
        md << "| " << cl.id << " | \"" << cell(cl.says) << "\" (" << cell(cl.where) << ") | — | — | "
           << cell(verdict_text(cl.verdict)) << " | " << cell(cl.reason) << " |\n";
      }
      continue;
    }
    bool first = true;
    for (const auto& row : cl.rows) {
      md << "| " << cl.id << ", " << row.env << " | " << cell(says_cell(cl, row, first)) << " | "
         << cell(measured_cell(row)) << " | " << cell(test_cell(row, decidable)) << " | " << verdict_cell(row.verdict)
         << " | " << cell(decidable ? row.reason : std::string()) << " |\n";
      first = false;
    }
  }
  // What it would take to decide the open rows: towards the claim (inconclusive) or against it
  // (leans against).
  for (const Verdict open : {Verdict::leans_against, Verdict::inconclusive}) {
    std::vector<std::string> notes;
    for (const auto& cl : c.claims)
      if (cl.decidable)
        for (const auto& row : cl.rows)
          if (row.verdict == open) notes.push_back(cat(cl.id, ", ", row.env, ", ", row.label, ": ", row.reason));
    if (notes.empty()) continue;
    md << "\n" << (open == Verdict::leans_against
                       ? "Rows that lean against the claim (the observed effect is on the opposite side, not significant; "
                         "seeds per group that would decide the opposite direction at "
                       : "Inconclusive rows (the observed effect is on the claimed side, not significant; seeds per group "
                         "for ")
       << c.target_power << " power at the strictest Holm level):\n\n";
    for (const auto& n : notes) md << "- " << n << "\n";
  }
  // A verdict means only as much as the reading of the claim it tests, so the reading is shown.
  bool any_reading = false;
  for (const auto& cl : c.claims)
    if (!cl.note.empty()) {
      if (!any_reading) md << "\nHow each claim was made precise (`note` in `reference/" << ref.id << ".toml`):\n\n";
      any_reading = true;
      md << "- " << cl.id << ": " << cl.note << "\n";
    }
  return md.str();
}

// The figure files with their captions, or why there are none.
std::string figures_section(const ReportInputs& in) {
  std::ostringstream md;
  md << "\n## Figures\n\n";
  if (in.figures.empty()) md << (in.figures_note.empty() ? "No figures." : in.figures_note) << "\n";
  for (const auto& f : in.figures) md << "![" << f.caption << "](" << f.path << ")\n\n*" << f.caption << "*\n\n";
  return md.str();
}

// Each analytic check part beside its closed-form or brute-force answer.
std::string checks_section(const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  std::ostringstream md;
  bool any_check = false;
  for (const auto& cl : c.claims) any_check |= cl.check_result.has_value();
  if (any_check) {
    md << "\n## Analytic checks\n\n| check | claim | part | expected | measured | tolerance | pass |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const auto& cl : c.claims) {
      if (!cl.check_result) continue;
      const CheckRecord& r = *cl.check_result;
      for (const auto& p : r.parts)
        md << "| " << r.name << " | " << cl.id << " | " << cell(p.what) << " | " << cell(p.expected.dump()) << " | "
           << cell(p.measured.dump()) << " | " << cell(json(p.tolerance).dump()) << " | " << (p.pass ? "yes" : "**no**")
           << " |\n";
    }
  }
  return md.str();
}

// How many runs, their compute time, the last replicate, and what did not complete.
std::string runs_section(const ReportInputs& in) {
  std::ostringstream md;
  md << "\n## Runs\n\n";
  std::map<std::string, int> status;
  double wall = 0;
  std::set<std::string> commits;
  std::vector<std::string> failures;
  const json run_list = in.runs.is_object() ? in.runs.value("runs", json::array()) : json::array();
  std::set<std::string> seen_hashes;
  size_t unique_runs = 0;
  for (const auto& r : run_list) {
    // Groups with identical settings share runs; count each run folder once.
    if (!r.value("hash", "").empty() && !seen_hashes.insert(r.value("hash", "")).second) continue;
    ++unique_runs;
    ++status[r.value("status", "")];
    wall += r.value("wall_s", 0.0);
    if (!r.value("git_commit", "").empty()) commits.insert(r.value("git_commit", ""));
    const std::string s = r.value("status", "");
    if (s != "complete" && s != "missing")
      failures.push_back(r.value("group", "") + " on " + r.value("env", "") + " seed " +
                         std::to_string(r.value("seed", 0)) + ": " + s + " — " + r.value("message", ""));
  }
  md << unique_runs << " runs in the grid of this budget:";
  for (const auto& [k, v] : status) md << " " << v << " " << k << ";";
  md << " compute time of the runs " << format_duration(wall) << " (sum of the runs' wall clock)";
  if (in.execution.is_object()) {
    // A resumed replicate ran only the runs still missing: its wall time covers those alone.
    const int executed = in.execution.value("runs_executed", -1), total = in.execution.value("runs_total", -1);
    md << "; the last `rlrepro replicate`";
    if (executed == 0 && total > 0) {
      // A replicate that found everything done says nothing about how the runs were made.
      md << " found all " << total << " runs complete and ran none";
    } else {
      if (executed >= 0 && total >= 0 && executed != total) md << " ran " << executed << " of the " << total << " runs and";
      md << " took " << format_duration(in.execution.value("wall_s", 0.0)) << " with --jobs "
         << in.execution.value("jobs", 1) << " on " << in.execution.value("host", std::string("?"));
    }
  }
  md << ".";
  if (!commits.empty()) md << " Which commits made them: see Provenance above.";
  md << "\n";
  const json missing_algos = in.runs.is_object() ? in.runs.value("missing_algos", json::array()) : json::array();
  if (!missing_algos.empty()) {
    std::vector<std::string> m;
    for (const auto& a : missing_algos) m.push_back(a.get<std::string>());
    md << "\nAlgorithms not implemented yet (their runs were skipped): " << join(m) << ".\n";
  }
  if (!failures.empty()) {
    md << "\nRuns that did not complete (left out of the samples):\n\n";
    for (const auto& f : failures) md << "- " << cell(f) << "\n";
  }
  return md.str();
}

// Each group's settings with their sources, the budget's overrides, and its grid.
std::string settings_section(const Reference& ref, const ReportInputs& in) {
  const std::string& budget = in.claims.budget;
  const Budget* b = ref.has_budget(budget) ? &ref.budget(budget) : nullptr;
  std::ostringstream md;
  md << "\n## Algorithm settings\n\n| group | algorithm | setting | source |\n|---|---|---|---|\n";
  for (const auto& g : ref.groups) {
    if (g.settings.empty()) md << "| " << g.name << " | " << g.algo << " | (registry defaults) | |\n";
    for (const auto& s : g.settings)
      md << "| " << g.name << " | " << g.algo << " | `" << s.key << "=" << s.value << "` | " << cell(s.source) << " |\n";
  }
  if (b)
    for (const auto& ov : b->overrides)
      for (const auto& s : ov.settings)
        md << "| " << join(ov.groups) << " | (budget " << budget << ") | `" << s.key << "=" << s.value << "` | "
           << cell(s.source) << " |\n";
  if (b) {
    md << "\nGrid of budget " << budget << ":\n\n| groups | envs | seeds | steps | eval every | eval episodes |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& blk : b->grid)
      md << "| " << join(blk.groups) << " | " << join(blk.envs) << " | " << blk.seeds.size() << " | " << blk.steps
         << " | " << blk.eval_every << " | " << blk.eval_episodes << " |\n";
  }
  return md.str();
}

// Where this replication departs from the paper, as the reference file records it.
std::string deviations_section(const Reference& ref) {
  std::ostringstream md;
  md << "\n## Deviations from the paper\n\n";
  if (ref.deviations.empty()) md << "None recorded.\n";
  for (const auto& d : ref.deviations) md << "- " << d << "\n";
  return md.str();
}

// The numbers the paper itself reports.
std::string paper_numbers_section(const Reference& ref) {
  std::ostringstream md;
  if (!ref.paper_numbers.empty()) {
    md << "\n## The paper's own numbers\n\n| where | what | algo | env | value |\n|---|---|---|---|---|\n";
    for (const auto& p : ref.paper_numbers) {
      md << "| " << cell(p.where) << " | " << cell(p.what) << " | " << p.algo << " | " << p.env << " | " << num(p.value);
      if (p.std) md << " ± " << num(*p.std);
      if (p.n) md << " (" << num(*p.n) << ")";
      md << " |\n";
    }
  }
  return md.str();
}

// Published numbers of the field beside our final returns of the matching group.
std::string context_section(const Reference& ref, const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  const std::string& budget = c.budget;
  std::ostringstream md;
  if (!ref.context.empty()) {
    md << "\n## Context: published numbers of the field\n\n"
          "Protocols differ (steps, env versions, training vs evaluation return); ours is the final return "
          "(mean of the last " << c.final_k << " evaluations) at budget " << budget << ".\n\n"
          "| algo | env | source | protocol | theirs | ours |\n|---|---|---|---|---|---|\n";
    for (const auto& x : ref.context) {
      std::string ours = "not run at this budget";
      for (const auto& cl : c.claims)
        for (const auto& row : cl.rows)
          for (const Measurement* side : row.sides())
            if (side->env == x.env && (side->group == x.algo || side->algo == x.algo) && cl.metric == "final_return")
              ours = format_measurement(*side);
      md << "| " << x.algo << " | " << x.env << " | " << cell(x.source) << " | " << cell(x.protocol) << " | "
         << num(x.value) << (x.std ? " ± " + num(*x.std) : "") << " | " << cell(ours) << " |\n";
    }
  }
  return md.str();
}

// The commands that remake every budget, with their costs.
std::string reproduce_section(const Reference& ref, const ReportInputs& in) {
  std::ostringstream md;
  md << "\n## Reproduce\n\n```sh\n";
  for (const auto& bud : ref.budgets) md << "make replicate PAPER=" << ref.id << " BUDGET=" << bud.name << "\n";
  md << "```\n\n";
  for (const auto& [name, cost] : in.budget_costs) md << "- `" << name << "`: " << cost << "\n";
  md << "\n`build/bin/rlrepro replicate --paper " << ref.id
     << " --budget <b> --dry-run` prints the grid and its cost before anything runs; finished runs are reused "
        "(`runs/"
     << ref.id << "/<hash>/final.json`).\n";
  return md.str();
}

}  // namespace

std::string render_report(const Reference& ref, const ReportInputs& in) {
  const ClaimsDocument& c = in.claims;
  std::ostringstream md;
  md << header_section(ref, in);
  md << provenance_section(c, in);
  md << verdicts_section(in);
  if (c.sequential) md << sequential_section(c);
  md << claims_section(ref, in);
  md << figures_section(in);
  md << checks_section(in);
  md << aggregate_section(c);
  md << fidelity_section(ref, in.fidelity, in.fidelity_source);
  md << runs_section(in);
  md << settings_section(ref, in);
  md << deviations_section(ref);
  md << paper_numbers_section(ref);
  md << context_section(ref, in);
  md << reproduce_section(ref, in);
  return md.str();
}

std::string render_index(const std::vector<IndexEntry>& entries) {
  std::ostringstream md;
  md << "# Reports\n\nGenerated by `rlrepro report` from the results found in `results/`; one row per paper and "
        "budget. Each report says which budget and commit produced it. Empirical claims are decided from runs; "
        "implementation checks are analytic computations of the theory the paper builds on, counted apart "
        "(`reference/SCHEMA.md`, Verdicts). Each report is rebuilt from its run archive (`runs/<budget>/<paper>/`), "
        "without training, by `rlrepro reanalyze`.\n\n"
        "| paper | budget | empirical: reproduced | not reproduced | leans against | inconclusive | not evaluated | "
        "tested rows decided | checks: pass | fail | commit | runs made by | report |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : entries) {
    const ClaimsDocument& c = e.claims;
    auto emp = [&](Verdict v) { return c.empirical.count(v) ? c.empirical.at(v) : 0; };
    auto chk = [&](Verdict v) { return c.checks.count(v) ? c.checks.at(v) : 0; };
    const int not_evaluated = emp(Verdict::not_at_budget) + emp(Verdict::not_evaluated);
    md << "| " << c.paper << " | " << c.budget << " | " << emp(Verdict::reproduced) << " | "
       << emp(Verdict::not_reproduced) << " | " << emp(Verdict::leans_against) << " | " << emp(Verdict::inconclusive)
       << " | " << not_evaluated << " | " << c.rows_decided << " of " << c.rows_tested << " | "
       << chk(Verdict::check_passes) << " | " << chk(Verdict::check_fails) << " | `" << c.commit << "` | " << runs_made_by(c) << " | [" << e.report_link << "](" << e.report_link
       << ") |\n";
  }
  return md.str();
}

}  // namespace rlrepro::replicate
