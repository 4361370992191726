#pragma once
// Algorithms by name: the built-in random baseline, then everything impl/algos registers.
#include <string>
#include <vector>

#include "algos/algo_entry.hpp"

namespace rlrepro {

const std::vector<AlgoEntry>& algo_registry();
const AlgoEntry& find_algo(const std::string& name);  // Error listing the known names

}  // namespace rlrepro
