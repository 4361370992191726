#include "stats/mann_whitney.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "scipy_runner.hpp"
#include "test_samples.hpp"

namespace rlrepro::stats {
namespace {

using testing::close_rel;

const char* method_name(MwuMethod m) {
  return m == MwuMethod::exact ? "exact" : m == MwuMethod::asymptotic ? "asymptotic" : "auto";
}

TEST(MannWhitney, MatchesScipyExactAsymptoticAndAutoOnManyRandomSamples) {
  const auto pairs = testing::sample_pairs(Rng(21), {1, 3, 4, 5, 6, 8, 10, 15, 30}, true);
  struct Case {
    MannWhitneyResult ours;
    MwuMethod asked;
  };
  std::vector<Case> cases;
  nlohmann::json request;
  for (const auto& pr : pairs) {
    const bool ties = [&] {
      std::vector<double> all(pr.x);
      all.insert(all.end(), pr.y.begin(), pr.y.end());
      std::sort(all.begin(), all.end());
      return std::adjacent_find(all.begin(), all.end()) != all.end();
    }();
    for (Alternative alt : {Alternative::two_sided, Alternative::greater, Alternative::less})
      for (MwuMethod m : {MwuMethod::exact, MwuMethod::asymptotic, MwuMethod::automatic})
        for (bool continuity : {true, false}) {
          // Exact assumes no ties and ignores continuity; beyond 15 per side it is asymptotic territory.
          if (m == MwuMethod::exact && (ties || !continuity || pr.x.size() > 15 || pr.y.size() > 15)) continue;
          cases.push_back({mann_whitney_u(pr.x, pr.y, alt, m, continuity), m});
          request["mwu"].push_back({{"x", pr.x}, {"y", pr.y}, {"alternative", to_string(alt)},
                                    {"method", method_name(m)}, {"continuity", continuity}});
        }
  }
  RLREPRO_SCIPY_OR_SKIP(scipy, request);
  int exact = 0, asymptotic = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& ref = scipy["mwu"][i];
    const auto& r = cases[i].ours;
    SCOPED_TRACE(request["mwu"][i].dump());
    EXPECT_EQ(r.u, ref["u"].get<double>());  // a sum of half-integers: exact in double
    // The exact p is a ratio of integers (ours exact, scipy's a float sum): 1e-12 relative.
    const double tolerance = r.method == MwuMethod::exact ? 1e-12 : 1e-9;
    (r.method == MwuMethod::exact ? exact : asymptotic)++;
    if (ref["p"].is_null()) {
      // Every value tied and no continuity correction: scipy's z is 0/0. We report p = 1 (no
      // evidence either way), the limit scipy itself reaches with the continuity correction.
      EXPECT_EQ(r.p, 1.0);
      continue;
    }
    EXPECT_TRUE(close_rel(r.p, ref["p"].get<double>(), tolerance)) << r.p << " vs " << ref["p"];
  }
  EXPECT_GT(exact, 300);
  EXPECT_GT(asymptotic, 600);
}

// The null distribution by brute force: every way of choosing which of the n_x + n_y ranks belong
// to x, counting U = sum of x's ranks - n_x (n_x + 1) / 2.
TEST(MannWhitney, ExactSurvivalFunctionMatchesBruteForceEnumeration) {
  for (int m = 1; m <= 6; ++m)
    for (int n = 1; n <= 7; ++n) {
      const int total = m + n;
      std::vector<double> count(static_cast<size_t>(m * n + 1), 0.0);
      double subsets = 0.0;
      for (unsigned mask = 0; mask < (1u << total); ++mask) {
        if (__builtin_popcount(mask) != m) continue;
        int rank_sum = 0;
        for (int b = 0; b < total; ++b)
          if (mask & (1u << b)) rank_sum += b + 1;
        count[static_cast<size_t>(rank_sum - m * (m + 1) / 2)] += 1.0;
        subsets += 1.0;
      }
      double tail = 0.0;
      for (int k = m * n; k >= 0; --k) {
        tail += count[static_cast<size_t>(k)];
        EXPECT_DOUBLE_EQ(mann_whitney_exact_sf(k, m, n), tail / subsets) << "m=" << m << " n=" << n << " k=" << k;
      }
      EXPECT_EQ(mann_whitney_exact_sf(m * n + 1, m, n), 0.0);
    }
}

// P(X > Y) + 0.5 P(X = Y) by counting all n_x n_y pairs, against the rank formula U / (n_x n_y).
TEST(MannWhitney, ProbabilityOfImprovementEqualsPairCount) {
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const auto x = testing::draw_sample(rng, 1 + k % 9, k % 2 == 0), y = testing::draw_sample(rng, 1 + k % 6, k % 2 == 0);
    double wins = 0.0;
    for (double a : x)
      for (double b : y) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
    EXPECT_NEAR(probability_of_improvement(x, y), wins / static_cast<double>(x.size() * y.size()), 1e-14);
  }
}

TEST(MannWhitney, RejectsExactWithTiesAndEmptySamples) {
  const std::vector<double> x{1.0, 2.0, 2.0}, y{3.0, 4.0}, none;
  EXPECT_THROW(mann_whitney_u(x, y, Alternative::two_sided, MwuMethod::exact), Error);
  EXPECT_EQ(mann_whitney_u(x, y).method, MwuMethod::asymptotic);  // scipy's auto choice with ties
  EXPECT_THROW(mann_whitney_u(x, none), Error);
  EXPECT_THROW(probability_of_improvement(none, y), Error);
}

}  // namespace
}  // namespace rlrepro::stats
