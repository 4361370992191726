#pragma once
// The pictures a report draws from the environments themselves, by library calls (no child
// process): a snapshot of each MuJoCo task at its nominal start state (OSMesa renderer), and the
// state-reward map of each multi-goal world (SPAC Fig. 1a/c) as CSV for the plotting script. Which
// envs get which picture follows the env registry's family, not the env's name.
#include <filesystem>
#include <ostream>
#include <set>
#include <string>

#include "replicate/reference.hpp"

namespace rlrepro::replicate {

// The envs of a budget's grid whose registry family is `family` ("mujoco", "multigoal", ...).
std::set<std::string> budget_envs_of_family(const Reference& ref, const std::string& budget, const std::string& family);

// reset(0) with reset noise 0, rendered at 256 x 256 into `png`, in a forked child so that a
// renderer that exits or crashes costs only the picture. False (with the reason on `out`) when the
// env or the renderer cannot draw it; the report then goes on without the snapshot.
bool write_start_snapshot(const std::string& env, const std::filesystem::path& png, std::ostream& out);

// The multi-goal world's state reward on a 71 x 71 grid over [-7, 7]^2 (the walls) into `csv`.
// False (with the reason on `out`) when `env` is not a multi-goal world.
bool write_reward_map(const std::string& env, const std::filesystem::path& csv, std::ostream& out);

}  // namespace rlrepro::replicate
