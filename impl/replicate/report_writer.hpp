#pragma once
// The Markdown report of one paper at one budget, made only from what analyze measured
// (claims.json as its types, replicate/claims_document.hpp; runs.json) and from the reference file
// (settings, deviations, context numbers).
// Pure text in, text out, so it is tested on synthetic results.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/build_info.hpp"
#include "replicate/claims_document.hpp"
#include "replicate/reference.hpp"

namespace rlrepro::replicate {

struct ReportFigure {
  std::string path;  // relative to the report file
  std::string caption;
};

struct ReportInputs {
  ClaimsDocument claims;     // claims.json
  nlohmann::json runs;       // runs.json
  nlohmann::json execution;  // execution.json of the last replicate (may be null)
  std::vector<ReportFigure> figures;
  std::string figures_note;  // why figures are missing, when they are
  // The baselines target's claims.json for the "Baseline fidelity" section (empty: none found), and
  // which file it is or where none was found.
  std::optional<ClaimsDocument> fidelity;
  std::string fidelity_source;
  // Per budget of the file: a one-line cost estimate for the reproduce section.
  std::vector<std::pair<std::string, std::string>> budget_costs;
  // The build that writes the report (by default this binary's), stated beside the analysing
  // build and the builds that made the runs.
  std::string report_commit = build::git_commit();
  bool report_dirty = build::git_dirty();
};

std::string render_report(const Reference& ref, const ReportInputs& in);

// reports/README.md: one row per (paper, budget) results file given (claims.json documents), with a
// link to its report.
struct IndexEntry {
  ClaimsDocument claims;
  std::string report_link;  // relative to reports/
};
std::string render_index(const std::vector<IndexEntry>& entries);

// "950.3 ± 31.2 (5)"; "950.3 (1)"; "no usable runs".
std::string format_measurement(const Measurement& sample);

}  // namespace rlrepro::replicate
