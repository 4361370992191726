#pragma once
// Every checked-in report from the committed run archives alone, in one call: for each budget folder
// of the archive (reports/runs/<budget>/) and each paper in it, `analyze` from those run records,
// then `report`, then the index. No run is trained. The analyses all come first, because a paper's
// report reads another's results (the "Baseline fidelity" section reads baselines' claims.json) and
// the index lists every results file.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "replicate/engine.hpp"

namespace rlrepro::replicate {

struct ReanalysisOptions {
  std::filesystem::path archive;       // holds <budget>/<paper>/<run hash>/...
  std::optional<std::string> budget;   // only this budget folder (default: all of them)
  bool figures = true;
};

// Returns the (paper, budget) pairs rebuilt, in the order reported. An archive folder whose name is
// not a paper of reference/ is an error that lists the papers; an empty archive is an error too.
std::vector<std::pair<std::string, std::string>> reanalyze_archives(const EnginePaths& paths,
                                                                    const ReanalysisOptions& options,
                                                                    const CheckRunner& checks, std::ostream& out);

}  // namespace rlrepro::replicate
