#pragma once
// Action validation shared by the small envs, with the messages the env conventions ask for:
// "<env> step <k>: action has 2 entries, expected 1" / "...: action[0] is NaN".
#include <string>

#include "envs/env.hpp"

namespace rlrepro {

// Throws unless `action` has `dim` finite entries. `step` is the 1-based number of the step
// being attempted.
void check_box_action(const std::string& env, int step, const Vec& action, int dim);
// Throws unless `action` is a 1-vector holding an integer in [0, n); returns that integer.
int check_discrete_action(const std::string& env, int step, const Vec& action, int n);
// Throws when the episode has ended and reset() has not been called since.
void check_episode_running(const std::string& env, int step, bool terminated, bool truncated);

}  // namespace rlrepro
