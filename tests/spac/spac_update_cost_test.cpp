// The GEMM list behind `rlrepro bench update --algo spac`'s FLOP figure, against a hand count from
// the layer sizes (2 m n k per product) of the passes that SpacCore::update runs.
#include <gtest/gtest.h>

#include "algos/spac/spac_core.hpp"
#include "core/param_set.hpp"

namespace rlrepro::algos {
namespace {

SpacSettings tiny(const std::string& policy, const std::string& baseline) {
  SpacSettings s;
  ParamSet ps;  // the modes parsed from their names, as a TOML file or --set gives them
  s.bind(ps);
  ps.set("policy", policy);
  ps.set("baseline", baseline);
  s.components = 3;
  s.hidden = {5, 4};
  return s;
}

double flops(const SpacSettings& s) {
  Rng init(1);
  SpacCore<double> core(s, 3, 2, 6, init);
  return core.update_cost(6).flops();
}

TEST(SpacUpdateCost, CountsEveryGemm) {
  // obs 3, act 2, hidden 5,4, per batch column:
  //   Gaussian policy 3-5-4-4: forward 2 (15 + 20 + 16) = 102; backward dW 102 + dx above layer 0
  //   2 (20 + 16) = 72. Q 5-5-4-1: forward 2 (25 + 20 + 4) = 98; backward 98 + 2 (20 + 4) = 146.
  //   V 3-5-4-1: forward 2 (15 + 20 + 4) = 78; backward 78 + 48 = 126.
  //   Update: pi(s) 102, Q(s, a~) 98, V(s) 78 + 126, policy backward 174, Vbar(s') 78, Q(s, a)
  //   98 + 146: 900.
  EXPECT_DOUBLE_EQ(flops(tiny("gaussian", "value")), 900.0 * 6);
  EXPECT_DOUBLE_EQ(flops(tiny("gaussian", "none")), 900.0 * 6);
  // The sampled baseline: a second draw a' ~ pi(s) (102) and Q(s, a') (98).
  EXPECT_DOUBLE_EQ(flops(tiny("gaussian", "sample")), 1100.0 * 6);
  // Mixture of 3: head 3 + 2 * 3 * 2 = 15 rows, policy 3-5-4-15: forward 2 (15 + 20 + 60) = 190,
  // backward 190 + 2 (20 + 60) = 350; the rest as above: 190 + 98 + 204 + 350 + 78 + 244 = 1164.
  EXPECT_DOUBLE_EQ(flops(tiny("mixture", "value")), 1164.0 * 6);
}

}  // namespace
}  // namespace rlrepro::algos
