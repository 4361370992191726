#pragma once
// Every archived report from the committed run archives alone, in one call: for each budget folder
// of the archive (reports/runs/<budget>/) and each paper in it, `analyze` from those run records,
// then `report`, then the index. No run is trained. The analyses all come first, because a paper's
// report reads another's results (the "Baseline fidelity" section reads baselines' claims.json) and
// the index lists every results file.
//
// The analyses go into an empty results folder, so that nothing from earlier local runs (another
// execution record, a stale baselines result, an index row) enters the pages: what is written
// depends on the archive and the reference files only.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "replicate/engine.hpp"

namespace rlrepro::replicate {

struct ReanalysisOptions {
  std::filesystem::path archive;       // holds <budget>/<paper>/<run hash>/...
  std::optional<std::string> budget;   // only this budget folder (default: all of them)
  bool figures = true;
};

// Returns the (paper, budget) pairs rebuilt, in the order reported. Everything is checked before the
// first analysis: paths.results must be empty or absent; every archive folder must name a paper of
// reference/, a budget of that paper, and hold at least one run; the archive must not be empty.
std::vector<std::pair<std::string, std::string>> reanalyze_archives(const EnginePaths& paths,
                                                                    const ReanalysisOptions& options,
                                                                    const CheckRunner& checks, std::ostream& out);

// Report pages under paths.reports that no pair of `rebuilt` writes (so a reanalysis leaves them as
// they are, out of the index), as paths relative to paths.reports, sorted.
std::vector<std::string> reports_without_archive(const EnginePaths& paths,
                                                 const std::vector<std::pair<std::string, std::string>>& rebuilt);

}  // namespace rlrepro::replicate
