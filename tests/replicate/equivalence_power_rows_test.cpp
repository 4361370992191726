// Power and seeds needed on equivalence rows (TOST and non-inferiority) in claims.json and the
// report. The power formulas themselves are checked against Monte Carlo and SciPy in
// tests/stats/equivalence_power_test.cpp; here the rows must carry them at the right inputs: the
// difference and sample standard deviations computed by hand from the samples, the row's margin and
// n, alpha for the power, alpha / Holm family size for the seeds needed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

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
  return rp::evaluate_claims(ref, ctx);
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
  ASSERT_EQ(row["verdict"], rp::kInconclusive);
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
  in.claims = r;
  const std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("about " + std::to_string(need.seeds) + " seeds per group"), std::string::npos);
}

// direction = "lower" negates the metric: the power is that of "a not worse (higher) than b by more
// than the margin" on the negated samples, whose difference is -(mean a - mean b).
TEST(EquivalencePowerRows, NonInferiorityRowUsesTheSignedDifference) {
  const auto ref = rp::parse_reference(
      kHeader + claim("ni", "test = \"noninferiority\"\ndirection = \"lower\"\nmargin = 0.2"), "demo.toml",
      "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", kB}});
  const json& row = r["claims"][0]["rows"][0];
  ASSERT_EQ(row["verdict"], rp::kInconclusive);
  const double diff = -(mean(kA) - mean(kB));  // -0.28: below -margin = -0.2, but not significantly
  EXPECT_DOUBLE_EQ(row["power"].get<double>(), st::noninferiority_power(diff, sd(kA), 5, sd(kB), 5, 0.2, 0.05));
  // The observed difference lies below -margin, so no number of seeds helps.
  EXPECT_EQ(row["seeds_needed"]["reached"], false);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("below -margin, so no number of seeds"), std::string::npos) << reason;
}

TEST(EquivalencePowerRows, TostOutsideTheMarginSaysNoSeedsHelp) {
  const std::vector<double> shifted = {11.0, 12.5, 10.5, 11.5, 11.0};  // b + 1: a - b' = -0.52
  const auto ref = rp::parse_reference(kHeader + claim("eq", "margin = 0.5"), "demo.toml", "demo");
  const json r = evaluate(ref, {{"a", kA}, {"b", shifted}});
  const json& row = r["claims"][0]["rows"][0];
  ASSERT_EQ(row["verdict"], rp::kInconclusive);
  ASSERT_GT(std::fabs(mean(kA) - mean(shifted)), 0.5);
  EXPECT_TRUE(row["power"].is_number());
  EXPECT_EQ(row["seeds_needed"]["reached"], false);
  const std::string reason = row["reason"];
  EXPECT_NE(reason.find("outside the margin, so no number of seeds"), std::string::npos) << reason;
}
