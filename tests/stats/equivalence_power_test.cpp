#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "scipy_runner.hpp"
#include "stats/descriptive.hpp"
#include "stats/equivalence.hpp"
#include "stats/power.hpp"

namespace rlrepro::stats {
namespace {

struct Setting {
  double delta, std_1, std_2;
  int n;
  double margin, alpha;
};

// (delta, sigma, n, margin) across the regimes: delta = 0, delta inside, delta near and at the
// margin, tiny n (df 2 .. 4), a tight margin, unequal spreads and a Holm-like small alpha. The
// last four are the ones the (slower) Welch-decision test uses.
const std::vector<Setting> kSettings = {
    {0.0, 1.0, 1.0, 5, 1.0, 0.05},  {0.0, 1.0, 1.0, 10, 0.8, 0.05},  {0.0, 2.0, 2.0, 3, 3.0, 0.05},
    {0.9, 1.0, 1.0, 20, 1.0, 0.05}, {-0.7, 1.0, 1.0, 40, 1.0, 0.05}, {0.5, 1.0, 1.0, 10, 1.0, 0.05},
    {1.0, 1.0, 1.0, 15, 1.0, 0.05}, {0.0, 1.0, 1.0, 12, 1.2, 0.01},  {0.3, 1.0, 2.0, 8, 1.5, 0.05},
};

// One simulated experiment: n seeds per group from N(delta, s1^2) and N(0, s2^2).
void draw(Rng& rng, const Setting& s, std::vector<double>& x, std::vector<double>& y) {
  x.resize(static_cast<size_t>(s.n));
  y.resize(static_cast<size_t>(s.n));
  for (double& v : x) v = rng.normal(s.delta, s.std_1);
  for (double& v : y) v = rng.normal(0.0, s.std_2);
}

// The TOST (or non-inferiority) decision of the pooled-variance t-test, written out here: with equal
// sizes its t statistics equal Welch's, and its df is the fixed n1 + n2 - 2, so Satterthwaite's model
// that the power formulas assume holds exactly when the spreads are equal.
bool pooled_rejects(const std::vector<double>& x, const std::vector<double>& y, double margin, double tc, bool tost) {
  const double n = static_cast<double>(x.size());
  const double sx = sample_std(x), sy = sample_std(y);
  const double se = std::sqrt((sx * sx + sy * sy) / n);
  const double d = mean(x) - mean(y);
  const bool above_low = (d + margin) / se > tc;
  return tost ? above_low && (d - margin) / se < -tc : above_low;
}

// Agreement of a computed power with the rejection rate of `reps` simulated experiments: 4.5 binomial
// standard errors (at the computed power, floored at p = 0.01 so that powers near 0 or 1 keep a
// nonzero band); a false failure has probability about 7e-6 per comparison.
double mc_band(double power, int reps) {
  const double p = std::clamp(power, 0.01, 0.99);
  return 4.5 * std::sqrt(p * (1 - p) / reps);
}

TEST(EquivalencePower, MatchesMonteCarloOfTheExactModel) {
  Rng root(2024);
  for (size_t k = 0; k < kSettings.size(); ++k) {
    const Setting& s = kSettings[k];
    if (s.std_1 != s.std_2) continue;  // the pooled model is exact for equal spreads only
    for (const bool tost : {true, false}) {
      constexpr int kReps = 20000;
      Rng rng = root.derive(2 * k + tost);
      const double tc =
          boost::math::quantile(boost::math::complement(boost::math::students_t(2.0 * s.n - 2), s.alpha));
      std::vector<double> x, y;
      int rejected = 0;
      for (int r = 0; r < kReps; ++r) {
        draw(rng, s, x, y);
        rejected += pooled_rejects(x, y, s.margin, tc, tost);
      }
      const double measured = static_cast<double>(rejected) / kReps;
      const double computed = tost ? tost_power(s.delta, s.std_1, s.n, s.std_2, s.n, s.margin, s.alpha)
                                   : noninferiority_power(s.delta, s.std_1, s.n, s.std_2, s.n, s.margin, s.alpha);
      EXPECT_NEAR(measured, computed, mc_band(computed, kReps))
          << (tost ? "tost" : "noninferiority") << " delta " << s.delta << " sigma " << s.std_1 << " n " << s.n
          << " margin " << s.margin << " alpha " << s.alpha;
    }
  }
}

// The decision the replication engine makes (welch_tost, whose df is estimated from the samples).
// The formula's model is then an approximation; at n >= 8 seeds per group its error is far below the
// Monte-Carlo band (measured with 20000 experiments per setting: at most 0.9 points), so it is held
// to that band there (four settings, to keep the test fast). At tiny n it is optimistic, so the smaller settings are left out here: at
// n = 3 (df 2..4) Welch's TOST rejected in 11.7% of experiments against a computed 15.3%, at n = 5
// in 6.0% against 6.9% (delta 0, margin one sigma); the report states the power as Satterthwaite's.
TEST(EquivalencePower, WelchTostDecisionMatchesAtEightSeedsOrMore) {
  Rng root(77);
  constexpr int kReps = 8000;
  for (size_t k = kSettings.size() - 4; k < kSettings.size(); ++k) {
    const Setting& s = kSettings[k];
    Rng rng = root.derive(k);
    std::vector<double> x, y;
    int rejected = 0;
    for (int r = 0; r < kReps; ++r) {
      draw(rng, s, x, y);
      rejected += welch_tost(x, y, -s.margin, s.margin).p < s.alpha;
    }
    const double measured = static_cast<double>(rejected) / kReps;
    const double computed = tost_power(s.delta, s.std_1, s.n, s.std_2, s.n, s.margin, s.alpha);
    EXPECT_NEAR(measured, computed, mc_band(computed, kReps))
        << "delta " << s.delta << " sigma " << s.std_1 << "/" << s.std_2 << " n " << s.n << " margin " << s.margin
        << " alpha " << s.alpha;
  }
}

TEST(EquivalencePower, MatchesScipyNoncentralTAndQuadrature) {
  Rng rng(31);
  nlohmann::json request;
  std::vector<double> tost, noninf;
  for (int k = 0; k < 90; ++k) {
    const double s1 = std::exp(rng.uniform(-2.0, 3.0));
    const double s2 = k % 4 == 0 ? 0.0 : std::exp(rng.uniform(-2.0, 3.0));  // one group exact sometimes
    const int n1 = 2 + static_cast<int>(rng.uniform_int(40));
    const int n2 = k % 2 == 0 ? n1 : 2 + static_cast<int>(rng.uniform_int(40));
    const double sd = std::sqrt(s1 * s1 / n1 + s2 * s2 / n2);
    const double margin = std::exp(rng.uniform(std::log(0.2), std::log(8.0))) * sd;
    // delta = 0 often (the usual planning value), otherwise anywhere from well inside to beyond.
    const double delta = k % 5 == 0 ? 0.0 : rng.uniform(-1.5, 1.5) * margin;
    const double alpha = k % 3 == 0 ? 0.05 : (k % 3 == 1 ? 0.01 : 0.05 / 12);
    tost.push_back(tost_power(delta, s1, n1, s2, n2, margin, alpha));
    noninf.push_back(noninferiority_power(delta, s1, n1, s2, n2, margin, alpha));
    request["margin_power"].push_back(
        {{"s1", s1}, {"s2", s2}, {"n1", n1}, {"n2", n2}, {"delta", delta}, {"margin", margin}, {"alpha", alpha}});
  }
  RLREPRO_SCIPY_OR_SKIP(ref, request);
  int informative = 0;
  for (size_t k = 0; k < tost.size(); ++k) {
    const auto& r = ref["margin_power"][k];
    SCOPED_TRACE(request["margin_power"][k].dump());
    // Boost's noncentral t against SciPy's nct (which wraps another Boost build) and against QUADPACK
    // on Satterthwaite's model; Gauss-Kronrod against QUADPACK for TOST: absolute agreement 1e-8.
    EXPECT_NEAR(noninf[k], r["noninferiority"].get<double>(), 1e-8);
    EXPECT_NEAR(noninf[k], r["noninferiority_integral"].get<double>(), 1e-8);
    EXPECT_NEAR(tost[k], r["tost"].get<double>(), 1e-8);
    // The joint probability lies between the Bonferroni-type bound and the smaller one-sided power.
    const double lo = r["noninferiority"].get<double>(), hi = r["upper_one_sided"].get<double>();
    EXPECT_LE(tost[k], std::min(lo, hi) + 1e-9);
    EXPECT_GE(tost[k], lo + hi - 1.0 - 1e-9);
    informative += tost[k] > 0.01 && tost[k] < 0.99;
  }
  EXPECT_GT(informative, 25);  // the cases span the interesting range, not only 0 and 1
}

TEST(EquivalencePower, SeedsNeededIsTheSmallestSufficientN) {
  struct Case {
    MarginTest test;
    double delta, s1, s2, margin, alpha;
  };
  const std::vector<Case> cases = {
      {MarginTest::tost, 0.0, 1.0, 1.0, 1.0, 0.05},          {MarginTest::tost, 0.5, 1.0, 2.0, 1.0, 0.05},
      {MarginTest::tost, 0.9, 1.0, 1.0, 1.0, 0.05 / 10},     {MarginTest::tost, -0.2, 3.0, 0.5, 1.0, 0.01},
      {MarginTest::noninferiority, 0.0, 1.0, 1.0, 0.5, 0.05}, {MarginTest::noninferiority, -0.4, 2.0, 1.0, 0.5, 0.005},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::Message() << (c.test == MarginTest::tost ? "tost" : "noninferiority") << " delta " << c.delta
                                    << " margin " << c.margin << " alpha " << c.alpha);
    const SeedsNeeded need = margin_seeds_needed(c.test, c.delta, c.s1, c.s2, c.margin, c.alpha, 0.8);
    ASSERT_TRUE(need.reached);
    const auto power = [&](int n) {
      return c.test == MarginTest::tost ? tost_power(c.delta, c.s1, n, c.s2, n, c.margin, c.alpha)
                                        : noninferiority_power(c.delta, c.s1, n, c.s2, n, c.margin, c.alpha);
    };
    EXPECT_DOUBLE_EQ(need.power, power(need.seeds));
    EXPECT_GE(need.power, 0.8);
    // Brute force: no smaller N reaches the target (every N up to 200, so the cases needing 2338 and
    // 5842 seeds, found by doubling and bisection, are checked at their first 200 and at N - 1).
    for (int n = 2; n < std::min(need.seeds, 200); ++n) ASSERT_LT(power(n), 0.8) << "n = " << n;
    EXPECT_LT(power(need.seeds - 1), 0.8);
  }
}

TEST(EquivalencePower, NoSeedsHelpOnTheWrongSideOfTheMargin) {
  for (const double delta : {1.0, 1.3, -1.0}) {
    const SeedsNeeded need = margin_seeds_needed(MarginTest::tost, delta, 1.0, 1.0, 1.0);
    EXPECT_FALSE(need.reached) << delta;
    // At |delta| = margin the power tends to alpha from below; beyond, to 0.
    EXPECT_LE(tost_power(delta, 1.0, 5000, 1.0, 5000, 1.0, 0.05), 0.05 + 1e-9) << delta;
  }
  EXPECT_FALSE(margin_seeds_needed(MarginTest::noninferiority, -0.5, 1.0, 1.0, 0.5).reached);
  // Just inside the margin: reachable, but only at thousands of seeds (past the plain scan).
  const SeedsNeeded far = margin_seeds_needed(MarginTest::noninferiority, -0.45, 1.0, 1.0, 0.5);
  EXPECT_TRUE(far.reached);
  EXPECT_GT(far.seeds, 1000);
  EXPECT_LT(noninferiority_power(-0.45, 1.0, far.seeds - 1, 1.0, far.seeds - 1, 0.5, 0.05), 0.8);
}

TEST(EquivalencePower, RejectsBadArguments) {
  EXPECT_THROW(tost_power(0.0, 1.0, 1, 1.0, 5, 1.0, 0.05), Error);      // n < 2
  EXPECT_THROW(tost_power(0.0, 0.0, 5, 0.0, 5, 1.0, 0.05), Error);      // no spread
  EXPECT_THROW(tost_power(0.0, 1.0, 5, 1.0, 5, 0.0, 0.05), Error);      // margin
  EXPECT_THROW(tost_power(0.0, 1.0, 5, 1.0, 5, 1.0, 0.5), Error);            // alpha: TOST degenerate
  EXPECT_THROW(noninferiority_power(0.0, 1.0, 5, 1.0, 5, 1.0, 1.0), Error);   // alpha
  EXPECT_THROW(margin_seeds_needed(MarginTest::tost, 0.0, 1.0, 1.0, 1.0, 0.05, 1.0), Error);
}

}  // namespace
}  // namespace rlrepro::stats
