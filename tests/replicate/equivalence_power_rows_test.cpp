// Power and seeds needed on equivalence rows (TOST and non-inferiority) in claims.json and the
// report. The power formulas themselves are checked against Monte Carlo and SciPy in
// tests/stats/equivalence_power_test.cpp; here the rows must carry them at the right inputs: the
// difference and sample standard deviations computed by hand from the samples, the row's margin and
// n, alpha for the power, alpha / Holm family size for the seeds needed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "tests/support/claims_file.hpp"
#include "replicate/claim_evaluation.hpp"
#include "replicate/reference.hpp"
#include "replicate/report_writer.hpp"
#include "stats/power.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
namespace st = rlrepro::stats;
using json = nlohmann::json;

namespace {

const std::string kHeader = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "a"
algo = "alpha"
[[group]]
name = "b"
algo = "alpha"
[budget.short]
seeds = 5
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["a", "b"]
envs = ["E"]
)";

std::string claim(const std::string& id, const std::string& body) {
  return "\n[[claim]]\nid = \"" + id + "\"\nsays = \"" + id + "\"\nwhere = \"Fig. 1\"\nbudgets = [\"short\"]\n" +
         "metric = \"final_return\"\nkind = \"equivalence\"\nenvs = [\"E\"]\npairs = [[\"a\", \"b\"]]\n" + body + "\n";
}

using Data = std::map<std::string, std::vector<double>>;  // group -> samples on E

json evaluate(const rp::Reference& ref, const Data& data) {
  rp::EvaluationContext ctx;
  ctx.budget = "short";
  ctx.has_algo = [](const std::string& a) { return a == "alpha"; };
  ctx.samples = [data](const std::string& g, const std::string&, const rp::MetricSpec&) {
    rp::GroupSample s;
    if (const auto it = data.find(g); it != data.end()) s.values = it->second;
    for (size_t i = 0; i < s.values.size(); ++i) s.seeds.push_back(i);
    return s;
  };
  return rlrepro::testing::as_claims_file(rp::evaluate_claims(ref, ctx));
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double a : v) s += (a - m) * (a - m);
  return std::sqrt(s / (v.size() - 1));
}

const std::vector<double> kA = {10.0, 12.0, 9.0, 11.0, 10.4};  // mean 10.48
const std::vector<double> kB = {10.0, 11.0, 9.5, 10.5, 10.0};  // mean 10.2

}  // namespace

// a - b = 0.28 with a 90% interval of about +-0.9 against a margin of 1: inconclusive, inside the margin.
TEST(EquivalencePowerRows, InconclusiveTostRowCarriesPowerAndSeedsNeeded) {
  const auto ref = rp::parse_reference(kHeader + claim("eq", "margin = 1.0"), "demo.toml", "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", kB}});
  const json& row = r["claims"][0]["rows"][0];
  ASSERT_EQ(row["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  const double diff = mean(kA) - mean(kB);
  ASSERT_NEAR(diff, 0.28, 1e-12);
  const double power = st::tost_power(diff, sd(kA), 5, sd(kB), 5, 1.0, 0.05);
  EXPECT_DOUBLE_EQ(row["power"].get<double>(), power);
  EXPECT_GT(power, 0.0);
  EXPECT_LT(power, 0.8);
  ASSERT_EQ(r["holm_family_size"], 1);
  const auto need = st::margin_seeds_needed(st::MarginTest::tost, diff, sd(kA), sd(kB), 1.0, 0.05, 0.8);
  ASSERT_TRUE(need.reached);
  EXPECT_EQ(row["seeds_needed"]["reached"], true);
  EXPECT_EQ(row["seeds_needed"]["seeds"], need.seeds);
  EXPECT_GT(need.seeds, 5);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("about " + std::to_string(need.seeds) + " seeds per group"), std::string::npos) << reason;

  // The report's list of inconclusive rows shows it.
  rp::ReportInputs in;
  in.claims = rp::read_claims_document(r);
  const std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("about " + std::to_string(need.seeds) + " seeds per group"), std::string::npos);
}

// direction = "lower" negates the metric: the power is that of "a not worse (higher) than b by more
// than the margin" on the negated samples, whose difference is -(mean a - mean b). That difference
// (-0.28) lies below -margin (-0.2) without significance: the row leans against the claim, with the
// seeds that would decide the opposite ("a worse than b by more than the margin") at 0.8 power.
TEST(EquivalencePowerRows, NonInferiorityRowBelowTheMarginLeansAgainst) {
  const auto ref = rp::parse_reference(
      kHeader + claim("ni", "test = \"noninferiority\"\ndirection = \"lower\"\nmargin = 0.2"), "demo.toml",
      "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", kB}});
  const json& row = r["claims"][0]["rows"][0];
  ASSERT_EQ(row["verdict"], rp::verdict_text(rp::Verdict::leans_against));
  EXPECT_EQ(r["claims"][0]["verdict"], rp::verdict_text(rp::Verdict::leans_against));
  const double diff = -(mean(kA) - mean(kB));
  EXPECT_DOUBLE_EQ(row["power"].get<double>(), st::noninferiority_power(diff, sd(kA), 5, sd(kB), 5, 0.2, 0.05));
  // The opposite test shifts the difference by the margin: -(diff + margin) = 0.08.
  const auto need = st::seeds_needed(-(diff + 0.2), sd(kA), sd(kB), 0.05, 0.8);
  EXPECT_EQ(row["seeds_needed_opposite"]["seeds"], need.seeds);
  EXPECT_EQ(row["seeds_needed_opposite"]["reached"], need.reached);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("observed: a worse than b by more than 0.2 on E"), std::string::npos) << reason;
  EXPECT_NE(reason.find("not significant (Holm p = "), std::string::npos) << reason;
  EXPECT_NE(reason.find("seeds per group would decide this opposite direction"), std::string::npos) << reason;
}

// a - b' = -0.52 lies outside the margin 0.5 without significance: leans against, and the seeds
// that would show it outside (by 0.02 on the nearer side, at alpha/2 per side).
TEST(EquivalencePowerRows, TostOutsideTheMarginLeansAgainst) {
  const std::vector<double> shifted = {11.0, 12.5, 10.5, 11.5, 11.0};  // b + 1
  const auto ref = rp::parse_reference(kHeader + claim("eq", "margin = 0.5"), "demo.toml", "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", shifted}});
  const json& row = r["claims"][0]["rows"][0];
  ASSERT_EQ(row["verdict"], rp::verdict_text(rp::Verdict::leans_against));
  const double diff = mean(kA) - mean(shifted);
  ASSERT_GT(std::fabs(diff), 0.5);
  EXPECT_TRUE(row["power"].is_number());
  const auto need = st::seeds_needed(std::fabs(diff) - 0.5, sd(kA), sd(shifted), 0.05 / 2, 0.8);
  EXPECT_EQ(row["seeds_needed_opposite"]["seeds"], need.seeds);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("observed: a and b apart by more than 0.5"), std::string::npos) << reason;
  // The phrase of the old reports is gone: it read as if the data were neutral.
  EXPECT_EQ(reason.find("no number of seeds would give power"), std::string::npos) << reason;
}

// A margin measured from the data (margin_rel) is a number we computed: the reason shows it to four
// significant digits, as the measurement cell does, not as the double's exact text. Here it is
// 0.333 x the mean of the two group means, 0.333 x (10.48 + 10.2) / 2 = 3.44322 (by hand).
TEST(EquivalencePowerRows, AMarginMeasuredFromTheDataIsShownToFourDigits) {
  const auto ref = rp::parse_reference(kHeader + claim("eq", "margin_rel = 0.333"), "demo.toml", "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", kB}});
  const json& row = r["claims"][0]["rows"][0];
  EXPECT_NEAR(row["margin"].get<double>(), 3.44322, 1e-9);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("within ±3.443 on E"), std::string::npos) << reason;
  EXPECT_EQ(reason.find("3.4432"), std::string::npos) << reason;
}
