#include "algos/algo_entry.hpp"

namespace rlrepro {

// Each algorithm family declares its registration function here and calls it below (one line
// each), so the registry lists every algorithm in a fixed order.
void register_algos(std::vector<AlgoEntry>& /*registry*/) {}

}  // namespace rlrepro
