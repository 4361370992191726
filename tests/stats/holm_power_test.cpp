#include "stats/holm.hpp"
#include "stats/power.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.hpp"
#include "scipy_runner.hpp"
#include "test_samples.hpp"

namespace rlrepro::stats {
namespace {

TEST(Holm, MatchesPlainPythonImplementation) {
  Rng rng(8);
  nlohmann::json request;
  std::vector<std::vector<double>> ours;
  for (int k = 0; k < 60; ++k) {
    std::vector<double> p(static_cast<size_t>(1 + k % 12));
    // Log-uniform p-values across 1e-6..1, with some repeated values and exact 0/1 ends.
    for (double& v : p) v = std::exp(rng.uniform(std::log(1e-6), 0.0));
    if (k % 5 == 0 && p.size() > 2) p[1] = p[0];
    if (k % 7 == 0) p[0] = (k % 2 == 0) ? 0.0 : 1.0;
    ours.push_back(holm_adjust(p));
    request["holm"].push_back(p);
  }
  RLREPRO_SCIPY_OR_SKIP(ref, request);
  for (size_t k = 0; k < ours.size(); ++k) {
    const auto expected = ref["holm"][k].get<std::vector<double>>();
    ASSERT_EQ(ours[k].size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(ours[k][i], expected[i]) << request["holm"][k].dump();
  }
}

TEST(Holm, IsMonotoneCappedAndNeverBelowTheRawP) {
  Rng rng(9);
  for (int k = 0; k < 100; ++k) {
    std::vector<double> p(static_cast<size_t>(1 + k % 9));
    for (double& v : p) v = rng.uniform();
    const auto adj = holm_adjust(p);
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_GE(adj[i], p[i]);
      EXPECT_LE(adj[i], 1.0);
      for (size_t j = 0; j < p.size(); ++j)
        if (p[i] < p[j]) {
          EXPECT_LE(adj[i], adj[j]);
        }
    }
    // The smallest p is multiplied by m (Bonferroni's step).
    const size_t i_min = static_cast<size_t>(std::min_element(p.begin(), p.end()) - p.begin());
    EXPECT_DOUBLE_EQ(adj[i_min], std::min(1.0, static_cast<double>(p.size()) * p[i_min]));
  }
  EXPECT_THROW(holm_adjust(std::vector<double>{0.1, 1.5}), Error);
  EXPECT_TRUE(holm_adjust(std::vector<double>{}).empty());
}

TEST(Power, MatchesColasFormulaEvaluatedWithScipy) {
  Rng rng(10);
  nlohmann::json request;
  std::vector<double> ours;
  for (int k = 0; k < 200; ++k) {
    const double s1 = std::exp(rng.uniform(-2.0, 3.0)), s2 = std::exp(rng.uniform(-2.0, 3.0));
    const int n1 = 2 + static_cast<int>(rng.uniform_int(30));
    const int n2 = k % 2 == 0 ? n1 : 2 + static_cast<int>(rng.uniform_int(30));  // Colas' equal-N case half the time
    const double effect = rng.uniform(-0.5, 3.0) * std::max(s1, s2);
    const double alpha = k % 3 == 0 ? 0.01 : 0.05;
    ours.push_back(n1 == n2 ? welch_power(effect, s1, s2, n1, alpha) : welch_power(effect, s1, n1, s2, n2, alpha));
    request["power"].push_back({{"effect", effect}, {"s1", s1}, {"s2", s2}, {"n1", n1}, {"n2", n2}, {"alpha", alpha}});
  }
  RLREPRO_SCIPY_OR_SKIP(ref, request);
  for (size_t k = 0; k < ours.size(); ++k) {
    const double expected = ref["power"][k]["power"].get<double>();
    EXPECT_TRUE(testing::close_rel(ours[k], expected, 1e-9))
        << ours[k] << " vs " << expected << " for " << request["power"][k].dump();
  }
}

// seeds_needed must return the first N at which the power (checked here with SciPy) reaches the target.
TEST(Power, SeedsNeededIsTheSmallestSufficientN) {
  struct Case { double effect, s1, s2, alpha, target; };
  const std::vector<Case> cases{{1.0, 1.0, 1.0, 0.05, 0.8}, {0.5, 1.0, 2.0, 0.05, 0.8}, {300, 250, 350, 0.05, 0.9},
                                {2.0, 1.0, 0.5, 0.01, 0.8}, {0.2, 1.0, 1.0, 0.05, 0.8}, {5.0, 1.0, 1.0, 0.05, 0.8}};
  nlohmann::json request;
  std::vector<SeedsNeeded> ours;
  for (const auto& c : cases) {
    ours.push_back(seeds_needed(c.effect, c.s1, c.s2, c.alpha, c.target));
    ASSERT_TRUE(ours.back().reached);
    for (int n : {ours.back().seeds - 1, ours.back().seeds})
      if (n >= 2) request["power"].push_back({{"effect", c.effect}, {"s1", c.s1}, {"s2", c.s2}, {"n1", n}, {"n2", n}, {"alpha", c.alpha}});
  }
  RLREPRO_SCIPY_OR_SKIP(ref, request);
  size_t row = 0;
  for (size_t k = 0; k < cases.size(); ++k) {
    if (ours[k].seeds > 2) {
      EXPECT_LT(ref["power"][row++]["power"].get<double>(), cases[k].target);
    }
    EXPECT_GE(ref["power"][row++]["power"].get<double>(), cases[k].target);
  }
  EXPECT_FALSE(seeds_needed(-1.0, 1.0, 1.0).reached);
  EXPECT_FALSE(seeds_needed(0.0, 1.0, 1.0).reached);
  EXPECT_THROW(welch_power(1.0, 0.0, 0.0, 5), Error);
  EXPECT_THROW(welch_power(1.0, 1.0, 1.0, 1), Error);
}

}  // namespace
}  // namespace rlrepro::stats
