// SPAC agents (Gaussian and mixture policy) saved and loaded through the Agent interface, as the
// trainer's checkpoints and --save-agent do; the check itself is in agent_round_trip.hpp.
#include <vector>

#include <gtest/gtest.h>

#include "algos/spac/spac_agent.hpp"
#include "core/param_set.hpp"
#include "tests/support/agent_round_trip.hpp"

namespace rlrepro::algos {
namespace {

SpacSettings small(const std::string& policy) {
  SpacSettings s;
  ParamSet ps;  // the modes parsed from their names, as a TOML file or --set gives them
  s.bind(ps);
  ps.set("policy", policy);
  s.components = 3;
  s.hidden = {16, 16};
  s.batch_size = 32;
  s.buffer_size = 150;  // wraps around during the warm-up
  s.start_steps = 60;
  return s;
}

void expect_round_trip(const SpacSettings& s, const Space& obs, const Space& act) {
  testing_round_trip::expect_round_trip([&](uint64_t seed) { return make_spac_agent(s, obs, act, seed); },
                                        obs.flat_dim());
}

TEST(SpacAgentRoundTrip, GaussianPolicyActsAndUpdatesIdenticallyAfterLoad) {
  // Actions in [-2, 2]^1: the unit-box scaling is on the path as well.
  expect_round_trip(small("gaussian"), Space::box(std::vector<int>{3}, -10, 10), Space::box(std::vector<int>{1}, -2, 2));
}

TEST(SpacAgentRoundTrip, MixturePolicyActsAndUpdatesIdenticallyAfterLoad) {
  expect_round_trip(small("mixture"), Space::box(std::vector<int>{2}, -10, 10), Space::box(std::vector<int>{2}, -1, 1));
}

}  // namespace
}  // namespace rlrepro::algos
