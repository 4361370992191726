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

std::string pval(const json& p) {
  if (!p.is_number()) return "n/a";
  const double v = p.get<double>();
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

// A verdict as the report shows it: the decided ones in bold. Unknown texts (an older
// claims.json) are shown as they are.
std::string verdict_cell(const std::string& v) {
  const auto parsed = parse_verdict(v);
  return parsed && is_decided(*parsed) ? "**" + v + "**" : v;
}

bool is_check_claim(const json& claim) { return claim.value("evidence", "") == "check" || claim.value("kind", "") == "analytic"; }

std::string measured_cell(const json& row) {
  if (row.contains("stable")) {
    std::string s = "range " + num(row.value("range_sensitive", kNaNd)) + " (";
    bool first = true;
    for (const auto& g : row["sensitive"]) {
      s += (first ? "" : "; ") + format_measurement(g);
      first = false;
    }
    s += ") vs range " + num(row.value("range_stable", kNaNd)) + " (";
    first = true;
    for (const auto& g : row["stable"]) {
      s += (first ? "" : "; ") + format_measurement(g);
      first = false;
    }
    return s + ")";
  }
  if (row.contains("better"))
    return format_measurement(row["better"]) + "; " + format_measurement(row["worse"]);
  if (row.contains("first")) {
    std::string s = cat(format_measurement(row["first"]), "; ", format_measurement(row["second"]));
    if (row.contains("margin"))
      s = row.value("test", "") == "noninferiority" ? cat(s, "; margin -", num(row["margin"].get<double>()), " (one-sided)")
                                                    : cat(s, "; margin ±", num(row["margin"].get<double>()));
    if (row.contains("effect") && row["effect"].contains("ci_1m2alpha"))
      s = cat(s, "; difference ", num(row["effect"]["mean_difference"].get<double>()), ", 90% CI [",
              num(row["effect"]["ci_1m2alpha"][0].get<double>()), ", ", num(row["effect"]["ci_1m2alpha"][1].get<double>()),
              "]");
    return s;
  }
  if (row.contains("sample")) return format_measurement(row["sample"]);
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
std::string sequential_section(const json& c) {
  const json& q = c["sequential"];
  std::ostringstream md;
  const int n = q.value("n", 0), K = q.value("K", 0);
  md << "\n## Sequential design\n\n"
     << "Stages of " << n << " seeds per group, at most " << K << " (up to " << n * K << " seeds per group); after each "
     << "stage AdaStop (Mathieu et al. 2023; `impl/stats/adastop.hpp`) tests every comparison still open, and the next "
     << "stage runs new seeds only for the (group, env) pairs of the comparisons still open. " << q.value("comparisons", 0)
     << " distinct comparisons form one family at alpha " << fmt_g(q.value("alpha_comparisons", 0.0)) << " ("
     << q.value("spending", "") << " spending over the interims, " << q.value("permutations", 0)
     << " permutations when they are not enumerated, seed " << q.value("seed", 0)
     << "); at each interim each comparison's statistic is divided by the standard deviation of all its scores so far "
        "(both groups pooled), so the boundary is in those units.\n\n";
  std::map<int, int> decided_at, rows_at;
  int open = 0;
  for (const auto& cl : c["claims"])
    for (const auto& r : cl.value("rows", json::array())) {
      if (!r.contains("adastop")) continue;
      const json& a = r["adastop"];
      if (a.value("decision", "") == "continue") ++open;
      else ++rows_at[a.value("interim", 0)], decided_at[a.value("interim", 0)] += a.value("decision", "") != "equal";
    }
  md << "| interim | seeds per group | boundary | comparison rows settled here | of them decided (larger or smaller) |\n"
        "|---|---|---|---|---|\n";
  const auto& b = q.value("boundaries", json::array());
  for (size_t k = 0; k < b.size(); ++k) {
    const int i = static_cast<int>(k) + 1;
    md << "| " << i << " | " << i * n << " | " << (b[k].is_number() ? fmt_g(b[k].get<double>()) : std::string("none"))
       << " | " << rows_at[i] << " | " << decided_at[i] << " |\n";
  }
  md << "\n" << q.value("interims_run", 0) << " of " << K << " interims run"
     << (q.value("done", false) ? "; every comparison is settled." : cat("; ", open, " comparison rows still open."));
  if (!q.value("waiting", "").empty()) md << " " << q.value("waiting", "") << ".";
  md << " \"Equal\" (no difference found by the last interim) settles a row without deciding it.\n";
  return md.str();
}

// The test and both directions' p-values: claimed direction and opposite, each Holm-adjusted
// (raw in brackets), and the family size. Rows of claims not tested at this budget show none.
std::string test_cell(const json& row, bool decidable) {
  if (row.contains("adastop")) {
    // Sequential budgets: the comparison's AdaStop decision, the interim and the seeds it used.
    const json& a = row["adastop"];
    return cat("AdaStop: ", a.value("decision", "?"), " at interim ", a.value("interim", 0), " of ", a.value("of", 0), " (",
               a.value("seeds_per_group", 0), " seeds per group); statistic ", fmt_g(a.value("statistic", 0.0)),
               ", boundary ", a["boundary"].is_number() ? fmt_g(a["boundary"].get<double>()) : std::string("none"));
  }
  std::string out = test_name(row.value("test", ""));
  if (!decidable) return out + " (not tested at this budget)";
  const bool claimed = row.value("p", json()).is_number(), opposite = row.value("p_opposite", json()).is_number();
  if (claimed)
    out += cat("; claimed: Holm p = ", pval(row.value("p_adjusted", json())), " (raw ", pval(row["p"]), ")");
  if (opposite)
    out += cat("; opposite: Holm p = ", pval(row.value("p_opposite_adjusted", json())), " (raw ", pval(row["p_opposite"]),
               ")");
  if ((claimed || opposite) && row.contains("family_size")) out += cat("; family ", row["family_size"].get<int>());
  return out;
}

std::string says_cell(const json& claim, const json& row, bool first) {
  // Built with cat(): GCC 12 warns falsely (-Wrestrict) on chains of std::string operator+.
  std::string s = row.value("label", "");
  if (claim.contains("metric")) s = cat(s, " (", claim["metric"].get<std::string>(), ")");
  if (first) s = cat("\"", claim.value("says", ""), "\" (", claim.value("where", ""), "): ", s);
  return s;
}

std::string short_commit(const json& commit) {
  if (!commit.is_string()) return "unknown";
  const std::string c = commit.get<std::string>();
  return c.substr(0, std::min<size_t>(c.size(), 12));
}

std::string build_text(const json& commit, bool dirty) {
  return cat("`", short_commit(commit), "`", dirty ? " (dirty: uncommitted changes)" : "");
}

// Which code made the runs, analysed them and wrote this page. A run's hash leaves the code version
// out (finished runs are reused across commits), so the page says when its numbers mix builds.
std::string provenance_section(const json& claims, const ReportInputs& in) {
  std::ostringstream md;
  md << "## Provenance\n\n";
  const json p = claims.value("provenance", json());
  const json analysis =
      p.is_object() ? p.value("analysis", json::object()) : json{{"commit", claims.value("commit", "")}, {"dirty", claims.value("dirty", false)}};
  const std::string analysed = analysis.value("commit", "");
  std::vector<std::string> warnings;
  md << "| what | commit | runs |\n|---|---|---|\n";
  std::set<std::string> run_commits;
  if (p.is_object()) {
    for (const auto& b : p.value("run_builds", json::array())) {
      // The runs the verdicts drew samples from; a group run only for the figures is counted in Runs below.
      md << "| runs read by the verdicts | " << build_text(b["commit"], b.value("dirty", false)) << " | " << b.value("runs", 0) << " |\n";
      if (b["commit"].is_string()) run_commits.insert(b["commit"].get<std::string>());
    }
    // Published curves read into run folders (groups with `imported` files): no build of ours made them.
    for (const auto& i : p.value("imported", json::array()))
      md << "| published curves (read, never trained) | " << i.value("source", "") << " | " << i.value("runs", 0) << " |\n";
    for (const auto& w : p.value("warnings", json::array())) warnings.push_back(w.get<std::string>());
  } else {
    warnings.push_back("claims.json has no provenance block (written by an older rlrepro); the runs' commits are unknown");
  }
  md << "| analysis (`rlrepro analyze`) | " << build_text(analysis.value("commit", json()), analysis.value("dirty", false))
     << " | |\n";
  md << "| this report (`rlrepro report`) | " << build_text(json(in.report_commit), in.report_dirty) << " | |\n\n";
  if (analysis.value("dirty", false)) warnings.push_back("the analysis ran on a build with uncommitted changes");
  if (in.report_dirty) warnings.push_back("this report was written by a build with uncommitted changes");
  if (!analysed.empty() && in.report_commit != analysed)
    warnings.push_back("this report was written by another commit than the one that analysed the runs");
  if (!warnings.empty()) {
    md << "> **Warning — mixed or uncommitted code.** ";
    for (size_t i = 0; i < warnings.size(); ++i) md << (i ? "; " : "") << warnings[i];
    md << ". Run folders are keyed by their spec, not by the code version, so finished runs are reused "
          "across commits; to get numbers from one clean commit, delete `runs/"
       << claims.value("paper", "") << "/` and rerun at that commit.\n\n";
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
std::string runs_made_by(const json& claims) {
  const json p = claims.value("provenance", json());
  if (!p.is_object()) return "unknown";
  std::vector<std::string> builds;
  for (const auto& b : p.value("run_builds", json::array()))
    builds.push_back(cat("`", short_commit(b["commit"]), "`", b.value("dirty", false) ? " dirty" : "", " (",
                         b.value("runs", 0), ")"));
  if (builds.empty()) return "no runs";
  return cat(p.value("single_clean_commit", false) ? "" : "**mixed or dirty:** ", join(builds, ", "));
}

}  // namespace

std::string format_measurement(const json& s) {
  const std::string who = s.value("group", "");
  const size_t n = s.value("n", size_t{0});
  std::string out = who.empty() ? "" : who + " ";
  if (n == 0) out += "no usable runs";
  else if (s.contains("ci95") && s["ci95"].is_array()) {
    const double lo = s["ci95"][0].get<double>(), hi = s["ci95"][1].get<double>();
    out += num(s["mean"].get<double>()) + " ± " + num((hi - lo) / 2) + " (" + std::to_string(n) + ")";
  } else {
    out += num(s["mean"].get<double>()) + " (" + std::to_string(n) + ")";
  }
  // Runs not made yet are not failures; say which is which.
  size_t not_run = 0, left_out = 0;
  if (s.contains("excluded"))
    for (const auto& e : s["excluded"]) (e.value("status", "") == "missing" ? not_run : left_out) += 1;
  if (left_out) out += ", " + std::to_string(left_out) + " run(s) left out";
  if (not_run) out += ", " + std::to_string(not_run) + " not run yet";
  return out;
}

namespace {

// The title, the budget and where the report comes from.
std::string header_section(const Reference& ref, const ReportInputs& in) {
  const json& c = in.claims;
  const std::string budget = c.value("budget", "");
  std::ostringstream md;
  md << "# " << ref.title << "\n\n";
  md << "Replication report for `" << ref.id << "` at budget **" << budget << "**";
  const Budget* b = ref.has_budget(budget) ? &ref.budget(budget) : nullptr;
  if (b && !b->description.empty()) md << " (" << b->description << ")";
  md << ". Generated by `rlrepro report` from `results/" << ref.id << "/" << budget
     << "/claims.json`, analysed at commit `" << c.value("commit", "?") << "`"
     << (c.value("dirty", false) ? " (uncommitted changes)" : "") << ". Every number below was measured at this budget;"
     << (ref.seed_file.empty() ? std::string(" this target has no paper: its claims hold our runs against the published curves of the groups below.")
                               : " the paper's text is `" + ref.seed_file + "`.")
     << "\n\n";
  return md.str();
}

// Verdict counts and one line per claim: empirical claims (decided from runs) first, the implementation
// checks apart.
std::string verdicts_section(const ReportInputs& in) {
  const json& c = in.claims;
  std::ostringstream md;
  const std::vector<Verdict> empirical_order = {Verdict::reproduced,   Verdict::not_reproduced, Verdict::leans_against,
                                                Verdict::inconclusive, Verdict::not_at_budget,  Verdict::not_evaluated};
  std::map<std::string, int> emp_counts, check_counts;
  for (const auto& cl : c["claims"]) ++(is_check_claim(cl) ? check_counts : emp_counts)[cl.value("verdict", "")];
  md << "## Empirical verdicts\n\n";
  md << "| verdict | claims |\n|---|---|\n";
  for (Verdict v : empirical_order)
    md << "| " << verdict_text(v) << " | " << (emp_counts.count(verdict_text(v)) ? emp_counts[verdict_text(v)] : 0) << " |\n";
  if (c.contains("sequential")) {
    md << "\n" << c.value("rows_decided", 0) << " of the " << c.value("rows_tested", 0)
       << " tested rows are decided (reproduced or not reproduced). Family-wise alpha " << c.value("alpha", 0.05)
       << ", split by the numbers of rows (`reference/SCHEMA.md`, Sequential budgets): the comparison rows are decided by "
          "AdaStop at alpha "
       << fmt_g(c["sequential"].value("alpha_comparisons", 0.0)) << " over all stages (Sequential design below), the "
       << c["sequential"].value("other_rows", 0) << " other rows by their fixed-sample tests at alpha "
       << fmt_g(c.value("alpha_other_rows", 0.0)) << ", Holm–Bonferroni over those with a p-value ("
       << c.value("holm_family_size", 0) << "); the outcomes are defined in `reference/SCHEMA.md` (Verdicts).\n\n";
  } else {
    md << "\n" << c.value("rows_decided", 0) << " of the " << c.value("rows_tested", 0)
       << " tested comparisons are decided (reproduced or not reproduced). Family-wise alpha " << c.value("alpha", 0.05)
       << ", Holm–Bonferroni over those " << c.value("holm_family_size", 0)
       << " comparisons, once for the claimed directions and once for the opposite ones; the outcomes are defined in "
          "`reference/SCHEMA.md` (Verdicts).\n\n";
  }
  md << "| claim | where | verdict | why |\n|---|---|---|---|\n";
  for (const auto& cl : c["claims"])
    if (!is_check_claim(cl))
      md << "| " << cl.value("id", "") << " | " << cell(cl.value("where", "")) << " | "
         << verdict_cell(cl.value("verdict", "")) << " | " << cell(cl.value("reason", "")) << " |\n";
  if (!check_counts.empty()) {
    md << "\n## Implementation checks\n\nAnalytic computations of the theory the paper builds on (checks/), with a "
          "closed-form or brute-force answer: they test our code against the mathematics, not the paper's "
          "experiments, and are not counted as reproduced claims.\n\n";
    md << "| claim | where | outcome | why |\n|---|---|---|---|\n";
    for (const auto& cl : c["claims"])
      if (is_check_claim(cl))
        md << "| " << cl.value("id", "") << " | " << cell(cl.value("where", "")) << " | "
           << verdict_cell(cl.value("verdict", "")) << " | " << cell(cl.value("reason", "")) << " |\n";
  }
  return md.str();
}

// Every row of every claim with the test that decided it, what it would take to decide the open rows,
// and how each claim was read.
std::string claims_section(const Reference& ref, const ReportInputs& in) {
  const json& c = in.claims;
  std::ostringstream md;
  md << "\n## Claims against measurements\n\n";
  md << "| claim | the paper says | we measured (mean ± 95% CI, n seeds) | test and p-values | verdict | why |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& cl : c["claims"]) {
    const bool decidable = cl.value("decidable", false);
    const auto& rows = cl["rows"];
    if (rows.empty()) {
      if (cl.value("kind", "") == "analytic" && cl.contains("check_result")) {
        const auto& r = cl["check_result"];
        int pass = 0, total = 0;
        for (const auto& p : r.value("parts", json::array())) {
          ++total;
          pass += p.value("pass", false);
        }
        md << "| " << cl.value("id", "") << " | \"" << cell(cl.value("says", "")) << "\" (" << cell(cl.value("where", ""))
           << ") | check `" << cl.value("check", "") << "`: " << pass << " of " << total << " parts pass | "
           << test_name("check") << " | " << verdict_cell(cl.value("verdict", "")) << " | "
           << cell(cl.value("reason", "")) << " |\n";
      } else {
        md << "| " << cl.value("id", "") << " | \"" << cell(cl.value("says", "")) << "\" (" << cell(cl.value("where", ""))
           << ") | — | — | " << cell(cl.value("verdict", "")) << " | " << cell(cl.value("reason", "")) << " |\n";
      }
      continue;
    }
    bool first = true;
    for (const auto& row : rows) {
      md << "| " << cl.value("id", "") << ", " << row.value("env", "") << " | " << cell(says_cell(cl, row, first)) << " | "
         << cell(measured_cell(row)) << " | " << cell(test_cell(row, decidable)) << " | "
         << verdict_cell(row.value("verdict", "")) << " | " << cell(decidable ? row.value("reason", "") : std::string())
         << " |\n";
      first = false;
    }
  }
  // What it would take to decide the open rows: towards the claim (inconclusive) or against it
  // (leans against).
  for (const Verdict open : {Verdict::leans_against, Verdict::inconclusive}) {
    std::vector<std::string> notes;
    for (const auto& cl : c["claims"])
      if (cl.value("decidable", false))
        for (const auto& row : cl["rows"])
          if (row.value("verdict", "") == verdict_text(open))
            notes.push_back(cl.value("id", "") + ", " + row.value("env", "") + ", " + row.value("label", "") + ": " +
                            row.value("reason", ""));
    if (notes.empty()) continue;
    md << "\n" << (open == Verdict::leans_against
                       ? "Rows that lean against the claim (the observed effect is on the opposite side, not significant; "
                         "seeds per group that would decide the opposite direction at "
                       : "Inconclusive rows (the observed effect is on the claimed side, not significant; seeds per group "
                         "for ")
       << c.value("target_power", 0.8) << " power at the strictest Holm level):\n\n";
    for (const auto& n : notes) md << "- " << n << "\n";
  }
  // A verdict means only as much as the reading of the claim it tests, so the reading is shown.
  bool any_reading = false;
  for (const auto& cl : c["claims"])
    if (cl.contains("note")) {
      if (!any_reading) md << "\nHow each claim was made precise (`note` in `reference/" << ref.id << ".toml`):\n\n";
      any_reading = true;
      md << "- " << cl.value("id", "") << ": " << cl.value("note", "") << "\n";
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
  const json& c = in.claims;
  std::ostringstream md;
  bool any_check = false;
  for (const auto& cl : c["claims"]) any_check |= cl.contains("check_result");
  if (any_check) {
    md << "\n## Analytic checks\n\n| check | claim | part | expected | measured | tolerance | pass |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const auto& cl : c["claims"]) {
      if (!cl.contains("check_result")) continue;
      const auto& r = cl["check_result"];
      for (const auto& p : r.value("parts", json::array()))
        md << "| " << r.value("name", "") << " | " << cl.value("id", "") << " | " << cell(p.value("what", "")) << " | "
           << cell(p.value("expected", json()).dump()) << " | " << cell(p.value("measured", json()).dump()) << " | "
           << cell(p.value("tolerance", json()).dump()) << " | " << (p.value("pass", false) ? "yes" : "**no**") << " |\n";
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
  const json& c = in.claims;
  const std::string budget = c.value("budget", "");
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
  const json& c = in.claims;
  const std::string budget = c.value("budget", "");
  std::ostringstream md;
  if (!ref.context.empty()) {
    md << "\n## Context: published numbers of the field\n\n"
          "Protocols differ (steps, env versions, training vs evaluation return); ours is the final return "
          "(mean of the last " << c.value("final_k", 5) << " evaluations) at budget " << budget << ".\n\n"
          "| algo | env | source | protocol | theirs | ours |\n|---|---|---|---|---|---|\n";
    for (const auto& x : ref.context) {
      std::string ours = "not run at this budget";
      for (const auto& cl : c["claims"])
        for (const auto& row : cl["rows"])
          for (const char* side : {"better", "worse", "sample", "first", "second"})
            if (row.contains(side) && row[side].value("env", "") == x.env &&
                (row[side].value("group", "") == x.algo || row[side].value("algo", "") == x.algo) &&
                cl.value("metric", "") == "final_return")
              ours = format_measurement(row[side]);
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
  const json& c = in.claims;
  std::ostringstream md;
  md << header_section(ref, in);
  md << provenance_section(c, in);
  md << verdicts_section(in);
  if (c.contains("sequential")) md << sequential_section(c);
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
    const json& c = e.claims;
    const json summary = c.value("summary", json::object());
    const json emp = summary.value("empirical", json::object()), chk = summary.value("checks", json::object());
    const int not_evaluated = emp.value(verdict_text(Verdict::not_at_budget), 0) + emp.value(verdict_text(Verdict::not_evaluated), 0);
    md << "| " << c.value("paper", "") << " | " << c.value("budget", "") << " | "
       << emp.value(verdict_text(Verdict::reproduced), 0) << " | " << emp.value(verdict_text(Verdict::not_reproduced), 0)
       << " | " << emp.value(verdict_text(Verdict::leans_against), 0) << " | "
       << emp.value(verdict_text(Verdict::inconclusive), 0) << " | " << not_evaluated << " | "
       << c.value("rows_decided", 0) << " of " << c.value("rows_tested", 0) << " | "
       << chk.value(verdict_text(Verdict::check_passes), 0) << " | " << chk.value(verdict_text(Verdict::check_fails), 0)
       << " | `" << c.value("commit", "") << "` | " << runs_made_by(c) << " | [" << e.report_link << "](" << e.report_link
       << ") |\n";
  }
  return md.str();
}

}  // namespace rlrepro::replicate
