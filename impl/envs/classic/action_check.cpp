#include "envs/classic/action_check.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro {

namespace {
const char* non_finite_name(double v) { return std::isnan(v) ? "NaN" : (v > 0 ? "+inf" : "-inf"); }
}  // namespace

void check_box_action(const std::string& env, int step, const Vec& action, int dim) {
  if (action.size() != dim)
    fail(env, " step ", step, ": action has ", action.size(), " entries, expected ", dim);
  for (int i = 0; i < dim; ++i)
    if (!std::isfinite(action[i])) fail(env, " step ", step, ": action[", i, "] is ", non_finite_name(action[i]));
}

int check_discrete_action(const std::string& env, int step, const Vec& action, int n) {
  if (action.size() != 1)
    fail(env, " step ", step, ": action has ", action.size(),
         " entries, expected 1 (the index of a discrete action)");
  const double a = action[0];
  if (!std::isfinite(a)) fail(env, " step ", step, ": action[0] is ", non_finite_name(a));
  if (a != std::floor(a)) fail(env, " step ", step, ": discrete action ", a, " is not an integer");
  if (a < 0 || a >= n) fail(env, " step ", step, ": discrete action ", a, " is out of range [0, ", n - 1, "]");
  return static_cast<int>(a);
}

void check_episode_running(const std::string& env, int step, bool terminated, bool truncated) {
  if (terminated || truncated)
    fail(env, " step ", step, ": the episode has already ended (", terminated ? "terminated" : "truncated",
         "); call reset() first");
}

}  // namespace rlrepro
