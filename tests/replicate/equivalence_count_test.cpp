// The equivalence (TOST / non-inferiority) and count ("k of n") claim kinds, and the provenance
// block, on synthetic per-seed samples. Expected p-values come from Welch's formula with Boost's t
// distribution written out here; expected verdicts from the rules of reference/SCHEMA.md applied by
// hand to the samples.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"
#include "tests/support/claims_file.hpp"
#include "replicate/claim_evaluation.hpp"
#include "replicate/reference.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

const std::string kHeader = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "a"
algo = "alpha"
[[group]]
name = "b"
algo = "alpha"
[[group]]
name = "c"
algo = "alpha"
[budget.short]
seeds = 5
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["a", "b", "c"]
envs = ["E", "F", "G"]
)";

using Data = std::map<std::pair<std::string, std::string>, std::vector<double>>;  // (group, env) -> samples

std::string claim(const std::string& id, const std::string& body) {
  return "\n[[claim]]\nid = \"" + id + "\"\nsays = \"" + id + "\"\nwhere = \"Fig. 1\"\nbudgets = [\"short\"]\n" +
         "metric = \"final_return\"\n" + body + "\n";
}

rp::Reference reference(const std::string& claims) { return rp::parse_reference(kHeader + claims, "demo.toml", "demo"); }

json evaluate(const std::string& claims, const Data& data,
              std::map<std::pair<std::string, std::string>, std::vector<rp::RunOrigin>> origins = {}) {
  rp::EvaluationContext ctx;
  ctx.budget = "short";
  ctx.has_algo = [](const std::string& a) { return a == "alpha"; };
  ctx.samples = [data, origins](const std::string& g, const std::string& env, const rp::MetricSpec&) {
    rp::GroupSample s;
    const auto it = data.find({g, env});
    if (it == data.end()) return s;
    s.values = it->second;
    for (size_t i = 0; i < s.values.size(); ++i) s.seeds.push_back(i);
    if (const auto o = origins.find({g, env}); o != origins.end()) s.origins = o->second;
    return s;
  };
  return rlrepro::testing::as_claims_file(rp::evaluate_claims(reference(claims), ctx));
}

const json& claim_of(const json& result, const std::string& id) {
  for (const auto& c : result["claims"])
    if (c["id"] == id) return c;
  ADD_FAILURE() << "no claim " << id;
  static const json none;
  return none;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double var(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double a : v) s += (a - m) * (a - m);
  return s / (v.size() - 1);
}
// Welch's one-sided p of "mean(x) - mean(y) > c", from the textbook formula.
double welch_p_above(const std::vector<double>& x, const std::vector<double>& y, double c) {
  const double vx = var(x) / x.size(), vy = var(y) / y.size();
  const double t = (mean(x) - mean(y) - c) / std::sqrt(vx + vy);
  const double df = (vx + vy) * (vx + vy) / (vx * vx / (x.size() - 1) + vy * vy / (y.size() - 1));
  return boost::math::cdf(boost::math::complement(boost::math::students_t(df), t));
}
// The (1 - 2 alpha) two-sided Welch interval of the difference.
std::pair<double, double> welch_interval(const std::vector<double>& x, const std::vector<double>& y, double conf) {
  const double vx = var(x) / x.size(), vy = var(y) / y.size();
  const double df = (vx + vy) * (vx + vy) / (vx * vx / (x.size() - 1) + vy * vy / (y.size() - 1));
  const double q = boost::math::quantile(boost::math::students_t(df), 0.5 + conf / 2);
  const double d = mean(x) - mean(y), se = std::sqrt(vx + vy);
  return {d - q * se, d + q * se};
}

const std::vector<double> kTen = {10.0, 12.0, 9.0, 11.0, 10.4};    // mean 10.48
const std::vector<double> kTen2 = {10.0, 11.0, 9.5, 10.5, 10.0};   // mean 10.2
const std::vector<double> kFifty = {50.0, 55.0, 48.0, 52.0, 51.0};  // mean 51.2

}  // namespace

TEST(EquivalenceClaims, TostPValueIsTheLargerOneSidedWelchP) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}};
  const json r = evaluate(claim("eq", "kind = \"equivalence\"\nenvs = [\"E\"]\ngroups = [\"a\", \"b\"]\nmargin = 2.0"), data);
  const json& c = claim_of(r, "eq");
  const json& row = c["rows"][0];
  const double expected = std::max(welch_p_above(kTen, kTen2, -2.0), 1.0 - welch_p_above(kTen, kTen2, 2.0));
  EXPECT_NEAR(row["p"].get<double>(), expected, 1e-12);
  // Outside the region: twice the smaller of "below -margin" and "above +margin".
  const double outside = 2.0 * std::min(1.0 - welch_p_above(kTen, kTen2, -2.0), welch_p_above(kTen, kTen2, 2.0));
  EXPECT_NEAR(row["p_opposite"].get<double>(), std::min(1.0, outside), 1e-12);
  ASSERT_LT(expected, 0.05);
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(row["first"]["samples"], json(kTen));
  EXPECT_EQ(row["second"]["samples"], json(kTen2));
  // Schuirmann: TOST at alpha <=> the (1 - 2 alpha) interval lies inside the region.
  const auto [lo, hi] = welch_interval(kTen, kTen2, 0.9);
  EXPECT_NEAR(row["effect"]["ci_1m2alpha"][0].get<double>(), lo, 1e-9);
  EXPECT_NEAR(row["effect"]["ci_1m2alpha"][1].get<double>(), hi, 1e-9);
  EXPECT_TRUE(lo > -2.0 && hi < 2.0);
}

TEST(EquivalenceClaims, FarApartIsNotReproducedAndStraddlingIsInconclusive) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}, {{"c", "E"}, kFifty}};
  const json r = evaluate(claim("far", "kind = \"equivalence\"\nenvs = [\"E\"]\npairs = [[\"a\", \"c\"]]\nmargin = 5.0") +
                              claim("tight", "kind = \"equivalence\"\nenvs = [\"E\"]\npairs = [[\"a\", \"b\"]]\nmargin = 0.5"),
                          data);
  EXPECT_EQ(claim_of(r, "far")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));
  // a - b = 0.28 with a 90% interval of about +-0.9: it straddles +-0.5, so neither side is shown.
  const auto [lo, hi] = welch_interval(kTen, kTen2, 0.9);
  ASSERT_TRUE(lo < -0.5 && hi > 0.5);
  EXPECT_EQ(claim_of(r, "tight")["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  EXPECT_EQ(r["holm_family_size"], 2);
}

TEST(EquivalenceClaims, RelativeMarginUsesThePairsMeanLevel) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}};
  const json r = evaluate(claim("rel", "kind = \"equivalence\"\nenvs = [\"E\"]\ngroups = [\"a\", \"b\"]\nmargin_rel = 0.1"), data);
  EXPECT_NEAR(claim_of(r, "rel")["rows"][0]["margin"].get<double>(), 0.1 * (10.48 + 10.2) / 2, 1e-12);
}

// margin_of = "second": the level is b's mean alone (10.2), measured from origin 2: 0.1 x 8.2 = 0.82;
// with margin_floor_sd = 1 the margin is at least b's sample sd: sd(kTen2) = sqrt(0.325) = 0.570 (below
// 0.82, so 0.82 stays); with origin 9.5 the relative part is 0.07 and the sd floor decides.
TEST(EquivalenceClaims, RelativeMarginOfTheSecondGroupWithASpreadFloor) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}};
  const std::string pair = "kind = \"equivalence\"\nenvs = [\"E\"]\npairs = [[\"a\", \"b\"]]\nmargin_rel = 0.1\nmargin_of = \"second\"\n";
  const json near = evaluate(claim("s", pair + "origin = 2.0\nmargin_floor_sd = 1.0"), data);
  EXPECT_NEAR(claim_of(near, "s")["rows"][0]["margin"].get<double>(), 0.82, 1e-12);
  const json floor = evaluate(claim("s", pair + "origin = 9.5\nmargin_floor_sd = 1.0"), data);
  EXPECT_NEAR(claim_of(floor, "s")["rows"][0]["margin"].get<double>(), std::sqrt(var(kTen2)), 1e-12);
  EXPECT_NEAR(std::sqrt(var(kTen2)), std::sqrt(0.325), 1e-12);
  EXPECT_NE(claim_of(floor, "s")["rows"][0]["margin_rule"].get<std::string>().find("across-seed sd"), std::string::npos);
}

TEST(EquivalenceClaims, GroupsMeanEveryPair) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}, {{"c", "E"}, kTen}};
  const json c = claim_of(
      evaluate(claim("all", "kind = \"equivalence\"\nenvs = [\"E\"]\ngroups = [\"a\", \"b\", \"c\"]\nmargin = 2.0"), data),
      "all");
  ASSERT_EQ(c["rows"].size(), 3u);
  EXPECT_EQ(c["rows"][0]["label"], "a ≈ b");
  EXPECT_EQ(c["rows"][1]["label"], "a ≈ c");
  EXPECT_EQ(c["rows"][2]["label"], "b ≈ c");
}

TEST(EquivalenceClaims, NonInferiorityTestsOneSideOfTheMargin) {
  const Data data = {{{"a", "E"}, kTen}, {{"c", "E"}, kFifty}};
  const std::string body = "kind = \"equivalence\"\ntest = \"noninferiority\"\nenvs = [\"E\"]\nmargin = 5.0\n";
  const json r = evaluate(claim("up", body + "pairs = [[\"c\", \"a\"]]") + claim("down", body + "pairs = [[\"a\", \"c\"]]") +
                              claim("low", body + "pairs = [[\"a\", \"c\"]]\ndirection = \"lower\""),
                          data);
  // c is far above a, so c is not worse than a; a is worse than c by far more than the margin.
  EXPECT_NEAR(claim_of(r, "up")["rows"][0]["p"].get<double>(), welch_p_above(kFifty, kTen, -5.0), 1e-12);
  EXPECT_EQ(claim_of(r, "up")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_NEAR(claim_of(r, "down")["rows"][0]["p_opposite"].get<double>(), 1.0 - welch_p_above(kTen, kFifty, -5.0), 1e-12);
  EXPECT_EQ(claim_of(r, "down")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));
  // Lower is better: a's smaller numbers are not worse than c's.
  EXPECT_EQ(claim_of(r, "low")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
}

TEST(EquivalenceClaims, LoaderNamesMissingOrBadMargins) {
  auto error_of = [](const std::string& body) {
    try {
      reference(claim("x", "kind = \"equivalence\"\nenvs = [\"E\"]\n" + body));
    } catch (const rlrepro::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]").find("margin: missing"), std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin = -1.0").find("margin: must be positive"), std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin = 1.0\nmargin_rel = 0.1").find("either margin or margin_rel"),
            std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\"]\nmargin = 1.0").find("at least two groups"), std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin = 1.0\nmargin_of = \"second\"").find("only a relative margin"),
            std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin_rel = 0.1\nmargin_of = \"first\"").find("not pair or second"),
            std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin_rel = 0.1\nmargin_floor_sd = 1.0").find("needs margin_of"),
            std::string::npos);
  EXPECT_NE(error_of("pairs = [[\"a\", \"a\"]]\nmargin = 1.0").find("with itself"), std::string::npos);
  EXPECT_NE(error_of("groups = [\"a\", \"b\"]\nmargin = 1.0\ntest = \"welch_one_sided\"").find("does not fit kind"),
            std::string::npos);
}

namespace {
// Three envs: a clearly beats b and c on E and F; on G c clearly beats a (b is level with a).
Data count_data() {
  return {{{"a", "E"}, kFifty}, {{"b", "E"}, kTen}, {{"c", "E"}, kTen2},
          {{"a", "F"}, kFifty}, {{"b", "F"}, kTen2}, {{"c", "F"}, kTen},
          {{"a", "G"}, kTen},   {{"b", "G"}, kTen2}, {{"c", "G"}, kFifty}};
}
std::string count(const std::string& id, const std::string& rule) {
  return claim(id, "kind = \"count\"\nenvs = [\"E\", \"F\", \"G\"]\nbetter = \"a\"\nworse = [\"b\", \"c\"]\n" + rule);
}
}  // namespace

TEST(CountClaims, WinsAndLossesPerEnvDecideAtLeastAndAtMost) {
  const json r = evaluate(count("two", "at_least = 2") + count("three", "at_least = 3") + count("never", "at_most = 0") +
                              count("two-at-most", "at_most = 2"),
                          count_data());
  // By hand: E and F are wins (every row reproduced), G a loss (a < c significant), so W = 2, L = 1.
  const json& two = claim_of(r, "two");
  ASSERT_EQ(two["rows"].size(), 6u);  // 3 envs x 2 worse groups
  ASSERT_EQ(two["envs_outcome"].size(), 3u);
  EXPECT_EQ(two["envs_outcome"][0]["outcome"], "win");
  EXPECT_EQ(two["envs_outcome"][1]["outcome"], "win");
  EXPECT_EQ(two["envs_outcome"][2]["outcome"], "loss");
  EXPECT_EQ(two["verdict"], rp::verdict_text(rp::Verdict::reproduced));                         // W = 2 >= 2
  EXPECT_EQ(claim_of(r, "three")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));     // n - L = 2 < 3
  EXPECT_EQ(claim_of(r, "never")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));     // W = 2 > 0
  EXPECT_EQ(claim_of(r, "two-at-most")["verdict"], rp::verdict_text(rp::Verdict::reproduced));  // L = 1 >= 3 - 2
  // Every row is a member of the paper's Holm family: 4 claims x 6 rows.
  EXPECT_EQ(r["holm_family_size"], 24);
  EXPECT_FALSE(two.contains("require"));
}

TEST(CountClaims, UndecidedEnvsLeaveItInconclusive) {
  Data data = count_data();
  data[{"c", "G"}] = kTen;  // G: a level with b and c -> undecided; W = 2, L = 0
  data[{"a", "F"}] = kTen;  // F: undecided too; W = 1, L = 0
  const json r = evaluate(count("two", "at_least = 2") + count("never", "at_most = 0"), data);
  EXPECT_EQ(claim_of(r, "two")["envs_outcome"][1]["outcome"], "undecided");
  EXPECT_EQ(claim_of(r, "two")["verdict"], rp::verdict_text(rp::Verdict::inconclusive));    // W = 1 < 2 and n - L = 3 >= 2
  EXPECT_EQ(claim_of(r, "never")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));  // W = 1 > 0
}

TEST(CountClaims, LoaderChecksTheCount) {
  auto error_of = [](const std::string& rule) {
    try {
      reference(count("x", rule));
    } catch (const rlrepro::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("").find("exactly one of at_least and at_most"), std::string::npos);
  EXPECT_NE(error_of("at_least = 1\nat_most = 1").find("exactly one"), std::string::npos);
  EXPECT_NE(error_of("at_least = 4").find("must lie in 1..3"), std::string::npos);
  EXPECT_NE(error_of("at_most = 3").find("must lie in 0..2"), std::string::npos);
  EXPECT_NE(error_of("at_least = 2\nrequire = \"any\"").find("not by require"), std::string::npos);
  EXPECT_EQ(error_of("at_least = 2"), "");
}

TEST(Provenance, CountsRunsPerBuildOnceAndWarnsOnMixedOrDirtyBuilds) {
  const Data data = {{{"a", "E"}, {1.0, 2.0}}, {{"b", "E"}, {3.0, 4.0}}};
  std::map<std::pair<std::string, std::string>, std::vector<rp::RunOrigin>> origins = {
      {{"a", "E"}, {{"h1", "c1", false, ""}, {"h2", "c1", false, ""}}}, {{"b", "E"}, {{"h3", "c2", true, ""}, {"h4", "c1", false, ""}}}};
  // Two claims read the same runs: each run folder still counts once.
  const std::string claims = claim("p", "kind = \"compare\"\nenvs = [\"E\"]\nbetter = \"b\"\nworse = \"a\"") +
                             claim("q", "kind = \"compare\"\nenvs = [\"E\"]\nbetter = \"a\"\nworse = \"b\"");
  const json r = evaluate(claims, data, origins);
  const json& p = r["provenance"];
  EXPECT_EQ(p["runs"], 4);
  ASSERT_EQ(p["run_builds"].size(), 2u);
  EXPECT_EQ(p["run_builds"][0], json({{"commit", "c1"}, {"dirty", false}, {"runs", 3}}));
  EXPECT_EQ(p["run_builds"][1], json({{"commit", "c2"}, {"dirty", true}, {"runs", 1}}));
  EXPECT_FALSE(p["single_clean_commit"].get<bool>());
  ASSERT_EQ(p["warnings"].size(), 2u);
  EXPECT_NE(p["warnings"][0].get<std::string>().find("2 different commits"), std::string::npos);
  EXPECT_NE(p["warnings"][1].get<std::string>().find("1 of 4 runs were built from a tree with uncommitted"),
            std::string::npos);
  // Per seed, the sample says which run and build it came from.
  EXPECT_EQ(claim_of(r, "p")["rows"][0]["better"]["origins"][0],
            json({{"run", "h3"}, {"commit", "c2"}, {"dirty", true}}));

  origins = {{{"a", "E"}, {{"h1", "c1", false, ""}, {"h2", "c1", false, ""}}}, {{"b", "E"}, {{"h3", "c1", false, ""}, {"h4", "c1", false, ""}}}};
  const json clean = evaluate(claims, data, origins)["provenance"];
  EXPECT_TRUE(clean["single_clean_commit"].get<bool>());
  EXPECT_TRUE(clean["warnings"].empty());
}

TEST(EquivalenceClaims, MarginPerEnvFromATable) {
  const Data data = {{{"a", "E"}, kTen}, {{"b", "E"}, kTen2}, {{"a", "F"}, kTen}, {{"b", "F"}, kTen2}};
  const std::string body = "kind = \"equivalence\"\nenvs = [\"E\", \"F\"]\ngroups = [\"a\", \"b\"]\n";
  const json c = claim_of(evaluate(claim("t", body + "margin = { E = 2.0, F = 0.5 }"), data), "t");
  EXPECT_EQ(c["rows"][0]["margin"], 2.0);
  EXPECT_EQ(c["rows"][1]["margin"], 0.5);
  EXPECT_THROW(reference(claim("u", body + "margin = { E = 2.0 }")), rlrepro::Error);           // F has none
  EXPECT_THROW(reference(claim("v", body + "margin = { E = 2.0, F = 1.0, G = 1.0 }")), rlrepro::Error);  // G not in envs
}
