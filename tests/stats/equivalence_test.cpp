#include "stats/equivalence.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "scipy_runner.hpp"
#include "stats/descriptive.hpp"
#include "stats/welch.hpp"
#include "test_samples.hpp"

namespace rlrepro::stats {
namespace {

using testing::close_rel;

TEST(Tost, MatchesScipyShiftedTtestIndOnManyRandomSamples) {
  Rng rng(21);
  const auto pairs = testing::sample_pairs(Rng(17), {2, 3, 4, 5, 7, 10, 20}, true);
  nlohmann::json request;
  std::vector<TostResult> ours;
  std::vector<DifferenceInterval> intervals;
  for (const auto& pr : pairs) {
    // Regions around, beside and far from the observed difference, so that p spans (0, 1).
    const double d = mean(pr.x) - mean(pr.y);
    const double spread = std::abs(pr.x[0] - pr.x[1]) + 1e-3;
    const double centre = d + rng.uniform(-2.0, 2.0) * spread;
    const double half = rng.uniform(0.1, 3.0) * spread;
    TostResult r;
    try {
      r = welch_tost(pr.x, pr.y, centre - half, centre + half);
    } catch (const Error&) {
      continue;  // tied samples can have zero variance on both sides
    }
    ours.push_back(r);
    intervals.push_back(welch_difference_interval(pr.x, pr.y, 0.9));
    request["tost"].push_back({{"x", pr.x}, {"y", pr.y}, {"low", centre - half}, {"high", centre + half}, {"confidence", 0.9}});
  }
  ASSERT_GT(ours.size(), 80u);
  RLREPRO_SCIPY_OR_SKIP(scipy, request);
  int inside = 0, equivalent = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    const auto& ref = scipy["tost"][i];
    const auto& r = ours[i];
    SCOPED_TRACE(request["tost"][i].dump());
    for (const char* key : {"p_above_low", "p_below_high", "p", "p_below_low", "p_above_high"}) {
      const double mine = key == std::string("p")             ? r.p
                          : key == std::string("p_above_low")  ? r.p_above_low
                          : key == std::string("p_below_high") ? r.p_below_high
                          : key == std::string("p_below_low")  ? r.p_below_low
                                                               : r.p_above_high;
      EXPECT_TRUE(close_rel(mine, ref[key].get<double>(), 1e-9, 1e-300)) << key << ": " << mine << " vs " << ref[key];
    }
    const double scale = std::abs(r.mean_difference) + 10.0 * r.standard_error;
    EXPECT_NEAR(intervals[i].low, ref["ci_low"].get<double>(), 1e-9 * scale);
    EXPECT_NEAR(intervals[i].high, ref["ci_high"].get<double>(), 1e-9 * scale);
    // Equivalence at 0.05 by TOST <=> the 90% interval lies inside the region (Schuirmann).
    const bool in = intervals[i].low > r.low && intervals[i].high < r.high;
    EXPECT_EQ(r.p < 0.05, in);
    inside += in;
    equivalent += r.p < 0.05;
  }
  // The construction only tests that equivalence when both outcomes occur.
  EXPECT_GT(inside, 5);
  EXPECT_LT(equivalent, static_cast<int>(ours.size()) - 5);
}

TEST(Tost, OneSidedPValuesAreComplementaryAndMatchShiftedWelch) {
  Rng rng(4);
  for (int k = 0; k < 40; ++k) {
    const auto x = testing::draw_sample(rng, 3 + k % 6, false), y = testing::draw_sample(rng, 2 + k % 5, false);
    const TostResult r = welch_tost(x, y, -5.0, 7.0);
    EXPECT_NEAR(r.p_above_low + r.p_below_low, 1.0, 1e-12);
    EXPECT_NEAR(r.p_below_high + r.p_above_high, 1.0, 1e-12);
    // Shifting x by the bound moves the Welch statistic onto the bound (an independent code path).
    std::vector<double> shifted = x;
    for (double& v : shifted) v += 5.0;
    EXPECT_NEAR(r.p_above_low, welch_t_test(shifted, y, Alternative::greater).p, 1e-10);
  }
}

TEST(Tost, RejectsAnEmptyRegionAndDegenerateSamples) {
  const std::vector<double> a{1.0, 2.0, 3.0}, b{2.0, 2.5}, same{3.0, 3.0};
  EXPECT_THROW(welch_tost(a, b, 1.0, 1.0), Error);
  EXPECT_THROW(welch_tost(a, b, 2.0, -2.0), Error);
  EXPECT_THROW(welch_tost(same, same, -1.0, 1.0), Error);
  EXPECT_THROW(welch_tost(a, {}, -1.0, 1.0), Error);
}

}  // namespace
}  // namespace rlrepro::stats
