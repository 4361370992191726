#include "algos/algo_entry.hpp"

namespace rlrepro {

void register_sac_algos(std::vector<AlgoEntry>&);
void register_ppo_algos(std::vector<AlgoEntry>&);
void register_dqn_algos(std::vector<AlgoEntry>&);
void register_deterministic_algos(std::vector<AlgoEntry>&);
void register_spac_algos(std::vector<AlgoEntry>&);
void register_eac_algos(std::vector<AlgoEntry>&);

// Each algorithm family declares its registration function here and calls it below (one line
// each), so the registry lists every algorithm in a fixed order.
void register_algos(std::vector<AlgoEntry>& registry) {
  register_sac_algos(registry);
  register_ppo_algos(registry);
  register_dqn_algos(registry);
  register_deterministic_algos(registry);
  register_spac_algos(registry);
  register_eac_algos(registry);
}

}  // namespace rlrepro
