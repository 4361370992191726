#include "stats/welch.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "scipy_runner.hpp"
#include "test_samples.hpp"

namespace rlrepro::stats {
namespace {

using testing::close_rel;
using testing::json_number;

TEST(Welch, MatchesScipyTtestIndOnManyRandomSamples) {
  const auto pairs = testing::sample_pairs(Rng(11), {2, 3, 4, 5, 7, 10, 20, 50}, true);
  const Alternative alternatives[] = {Alternative::two_sided, Alternative::greater, Alternative::less};
  nlohmann::json request;
  std::vector<WelchResult> ours;
  for (const auto& pr : pairs)
    for (Alternative alt : alternatives) {
      const double confidence = alt == Alternative::two_sided ? 0.95 : 0.9;
      bool degenerate = false;
      try {
        ours.push_back(welch_t_test(pr.x, pr.y, alt, confidence));
      } catch (const Error&) {
        degenerate = true;  // tied samples can have zero variance on both sides
      }
      if (degenerate) continue;
      request["welch"].push_back({{"x", pr.x}, {"y", pr.y}, {"alternative", to_string(alt)}, {"confidence", confidence}});
    }
  ASSERT_GT(ours.size(), 150u);
  RLREPRO_SCIPY_OR_SKIP(scipy, request);
  for (size_t i = 0; i < ours.size(); ++i) {
    const auto& ref = scipy["welch"][i];
    const auto& r = ours[i];
    SCOPED_TRACE(request["welch"][i].dump());
    EXPECT_TRUE(close_rel(r.t, ref["t"].get<double>(), 1e-9)) << r.t << " vs " << ref["t"];
    EXPECT_TRUE(close_rel(r.df, ref["df"].get<double>(), 1e-9)) << r.df << " vs " << ref["df"];
    EXPECT_TRUE(close_rel(r.p, ref["p"].get<double>(), 1e-9)) << r.p << " vs " << ref["p"];
    // An interval end is diff -/+ q * se; relative to the size of those terms, since the end itself
    // can be near zero through cancellation.
    const double scale = std::abs(r.mean_difference) + 10.0 * r.standard_error;
    EXPECT_TRUE(close_rel(r.ci_low, json_number(ref["ci_low"]), 1e-9 * scale / std::max(std::abs(r.ci_low), 1e-300)))
        << r.ci_low << " vs " << ref["ci_low"];
    EXPECT_TRUE(close_rel(r.ci_high, json_number(ref["ci_high"]), 1e-9 * scale / std::max(std::abs(r.ci_high), 1e-300)))
        << r.ci_high << " vs " << ref["ci_high"];
  }
}

TEST(Welch, OneSidedPValuesAreComplementaryAndSwapSymmetric) {
  Rng rng(5);
  for (int k = 0; k < 50; ++k) {
    const auto x = testing::draw_sample(rng, 3 + k % 7, false), y = testing::draw_sample(rng, 4 + k % 5, false);
    const double greater = welch_t_test(x, y, Alternative::greater).p;
    // For a continuous statistic P(T > t) + P(T < t) = 1; swapping the samples negates t.
    EXPECT_NEAR(greater + welch_t_test(x, y, Alternative::less).p, 1.0, 1e-12);
    EXPECT_NEAR(greater, welch_t_test(y, x, Alternative::less).p, 1e-12);
    EXPECT_NEAR(welch_t_test(x, y).p, 2.0 * std::min(greater, 1.0 - greater), 1e-12);
  }
}

TEST(Welch, RejectsTooSmallOrDegenerateSamples) {
  const std::vector<double> one{1.0}, two{1.0, 2.0}, same{3.0, 3.0, 3.0};
  EXPECT_THROW(welch_t_test(one, two), Error);
  EXPECT_THROW(welch_t_test(same, same), Error);
  EXPECT_THROW(welch_t_test(two, two, Alternative::two_sided, 1.5), Error);
}

}  // namespace
}  // namespace rlrepro::stats
