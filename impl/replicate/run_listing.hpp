#pragma once
// `rlrepro replicate --list-hashes`: the expanded grid of a budget, one tab-separated line per
// planned run (group, algo, env, seed, steps, hash, whether runs/<paper>/<hash>/final.json exists),
// so a run folder can be matched to its spec without reading config.json. Lines that begin with '#'
// are comments: the column names first, and the groups left out because their algorithm is missing.
#include <string>

#include "replicate/run_grid.hpp"

namespace rlrepro::replicate {

std::string list_run_hashes(const GridPlan& plan);

}  // namespace rlrepro::replicate
