// Verdict rules on synthetic per-seed samples. Expected p-values are computed here from Welch's
// formula with Boost's t distribution, and Holm's adjustment by hand, independently of the engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <boost/math/distributions/students_t.hpp>

#include "tests/support/claims_file.hpp"
#include "replicate/claim_evaluation.hpp"
#include "replicate/reference.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

const std::string kHeader = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "good"
algo = "alpha"
[[group]]
name = "bad"
algo = "alpha"
[[group]]
name = "same1"
algo = "alpha"
[[group]]
name = "same2"
algo = "alpha"
[[group]]
name = "ghost"
algo = "unwritten"
[[group]]
name = "s1"
algo = "alpha"
[[group]]
name = "s2"
algo = "alpha"
[[group]]
name = "n1"
algo = "alpha"
[[group]]
name = "n2"
algo = "alpha"

[budget.short]
seeds = 5
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["good", "bad", "same1", "same2", "ghost", "s1", "s2", "n1", "n2"]
envs = ["E"]

[budget.smoke]
seeds = 2
steps = 10
eval_every = 5
eval_episodes = 1
[[budget.smoke.grid]]
groups = ["good", "bad"]
envs = ["E"]
)";

std::string claim(const std::string& id, const std::string& body) {
  return "\n[[claim]]\nid = \"" + id + "\"\nsays = \"" + id + "\"\nwhere = \"Fig. 1\"\n" + body + "\n";
}

std::string compare(const std::string& id, const std::string& better, const std::string& worse,
                    const std::string& extra = "budgets = [\"short\"]") {
  return claim(id, "kind = \"compare\"\nmetric = \"final_return\"\nenvs = [\"E\"]\nbetter = \"" + better +
                       "\"\nworse = \"" + worse + "\"\n" + extra);
}

std::map<std::string, std::vector<double>> samples() {
  return {
      {"good", {100, 104, 98, 102, 101}},
      {"bad", {50, 55, 48, 52, 51}},
      {"same1", {10, 12, 9, 11, 10.4}},
      {"same2", {10, 11, 9.5, 10.5, 10}},
      {"s1", {100, 101, 99, 100, 100.5}},
      {"s2", {101, 100, 102, 100, 101.5}},
      {"n1", {50, 51, 49, 50, 50.5}},
      {"n2", {150, 151, 149, 150, 150.5}},
  };
}

rp::EvaluationContext context(const std::string& budget, std::map<std::string, std::vector<double>> data = samples()) {
  rp::EvaluationContext ctx;
  ctx.budget = budget;
  ctx.has_algo = [](const std::string& a) { return a == "alpha"; };
  ctx.samples = [data](const std::string& g, const std::string&, const rp::MetricSpec&) {
    rp::GroupSample s;
    const auto it = data.find(g);
    if (it == data.end()) return s;
    s.values = it->second;
    for (size_t i = 0; i < s.values.size(); ++i) s.seeds.push_back(i);
    return s;
  };
  ctx.checks = [](const std::string& name) -> std::optional<json> {
    if (name == "passes") return json{{"name", name}, {"pass", true}, {"parts", json::array()}};
    if (name == "fails") return json{{"name", name}, {"pass", false}, {"parts", json::array()}};
    return std::nullopt;
  };
  return ctx;
}

json evaluate(const std::string& claims, const std::string& budget = "short",
              std::map<std::string, std::vector<double>> data = samples()) {
  const rp::Reference ref = rp::parse_reference(kHeader + claims, "demo.toml", "demo");
  return rlrepro::testing::as_claims_file(rp::evaluate_claims(ref, context(budget, std::move(data))));
}

const json& claim_of(const json& result, const std::string& id) {
  for (const auto& c : result["claims"])
    if (c["id"] == id) return c;
  ADD_FAILURE() << "no claim " << id;
  static const json none;
  return none;
}

// Welch's one-sided p (x > y), from the textbook formula.
double welch_p_greater(const std::vector<double>& x, const std::vector<double>& y) {
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  auto var = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double a : v) s += (a - m) * (a - m);
    return s / (v.size() - 1);
  };
  const double vx = var(x) / x.size(), vy = var(y) / y.size();
  const double t = (mean(x) - mean(y)) / std::sqrt(vx + vy);
  const double df = (vx + vy) * (vx + vy) / (vx * vx / (x.size() - 1) + vy * vy / (y.size() - 1));
  return boost::math::cdf(boost::math::complement(boost::math::students_t(df), t));
}

}  // namespace

TEST(Verdicts, ClearWinIsReproduced) {
  const json r = evaluate(compare("win", "good", "bad"));
  const json& c = claim_of(r, "win");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  const json& row = c["rows"][0];
  EXPECT_NEAR(row["p"].get<double>(), welch_p_greater(samples()["good"], samples()["bad"]), 1e-12);
  EXPECT_EQ(row["better"]["samples"], json(samples()["good"]));
  EXPECT_EQ(row["better"]["seeds"].size(), 5u);
  EXPECT_NEAR(row["effect"]["mean_difference"].get<double>(), 101.0 - 51.2, 1e-9);
}

TEST(Verdicts, ClearLossIsNotReproduced) {
  const json c = claim_of(evaluate(compare("loss", "bad", "good")), "loss");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));
  EXPECT_LT(c["rows"][0]["p_opposite_adjusted"].get<double>(), 0.05);
}

TEST(Verdicts, NoiseIsInconclusiveWithPowerAndSeedsNeeded) {
  const json c = claim_of(evaluate(compare("noise", "same1", "same2")), "noise");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  const json& row = c["rows"][0];
  ASSERT_TRUE(row["power"].is_number());
  EXPECT_GT(row["power"].get<double>(), 0.0);
  EXPECT_LT(row["power"].get<double>(), 0.8);
  ASSERT_TRUE(row.contains("seeds_needed"));
  EXPECT_TRUE(row["seeds_needed"]["reached"].get<bool>());
  EXPECT_GT(row["seeds_needed"]["seeds"].get<int>(), 5);
  EXPECT_NE(row["reason"].get<std::string>().find("seeds"), std::string::npos);
}

// The decided row says which direction decided it, both directions' p-values and the family
// size; the claim's reason names that row. Expected p-values: Welch from the textbook formula,
// Holm over a family of one is the raw p.
TEST(Verdicts, ADecidedRowShowsBothDirectionsAndTheRowThatDecided) {
  const json c = claim_of(evaluate(compare("loss", "bad", "good")), "loss");
  const json& row = c["rows"][0];
  const double p_claim = welch_p_greater(samples()["bad"], samples()["good"]);
  const double p_opp = welch_p_greater(samples()["good"], samples()["bad"]);
  EXPECT_NEAR(row["p"].get<double>(), p_claim, 1e-12);
  EXPECT_NEAR(row["p_opposite"].get<double>(), p_opp, 1e-12);
  EXPECT_NEAR(row["p_adjusted"].get<double>(), p_claim, 1e-12);
  EXPECT_NEAR(row["p_opposite_adjusted"].get<double>(), p_opp, 1e-12);
  EXPECT_EQ(row["family_size"], 1);
  const std::string why = row["reason"];
  EXPECT_EQ(why.rfind("good significantly higher than bad on E in final return (mean of the last 5 evaluations", 0), 0u)
      << why;
  EXPECT_NE(why.find(", Holm p = "), std::string::npos) << why;
  EXPECT_NE(why.find(" of 1"), std::string::npos) << why;
  const std::string claim_why = c["reason"];
  EXPECT_NE(claim_why.find("decided by E bad > good (good significantly higher than bad"), std::string::npos)
      << claim_why;
}

// Observed effect on the opposite side without significance: "leans against", with the seeds per
// group that would decide the opposite direction (stats::seeds_needed at the observed effect).
TEST(Verdicts, AnOppositeEffectWithoutSignificanceLeansAgainst) {
  const json c = claim_of(evaluate(compare("lean", "same2", "same1")), "lean");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::leans_against));
  const json& row = c["rows"][0];
  EXPECT_EQ(row["verdict"], rp::verdict_text(rp::Verdict::leans_against));
  ASSERT_TRUE(row.contains("seeds_needed_opposite"));
  EXPECT_GT(row["seeds_needed_opposite"]["seeds"].get<int>(), 5);
  const std::string why = row["reason"];
  EXPECT_EQ(why.rfind("observed: same1 higher than same2 on E", 0), 0u) << why;
  EXPECT_NE(why.find("not significant (Holm p = "), std::string::npos) << why;
  EXPECT_NE(why.find("would decide this opposite direction"), std::string::npos) << why;
  EXPECT_EQ(why.find("no number of seeds"), std::string::npos) << why;
  // The same data in the claimed direction are merely inconclusive.
  EXPECT_EQ(claim_of(evaluate(compare("lean", "same1", "same2")), "lean")["verdict"],
            rp::verdict_text(rp::Verdict::inconclusive));
}

TEST(Verdicts, BudgetNotListedIsNotEvaluatedEvenWhenItWouldWin) {
  const json c = claim_of(evaluate(compare("win", "good", "bad"), "smoke"), "win");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::not_at_budget));
  EXPECT_FALSE(c["decidable"].get<bool>());
  // Measured and shown, but with no p-value: one would read like evidence at a budget that cannot
  // decide the claim.
  EXPECT_TRUE(c["rows"][0].contains("better"));
  EXPECT_FALSE(c["rows"][0].contains("p"));
  EXPECT_FALSE(c["rows"][0].contains("p_adjusted"));
  EXPECT_EQ(c["rows"][0]["verdict"], rp::verdict_text(rp::Verdict::not_at_budget));
}

TEST(Verdicts, MissingAlgorithmIsNotEvaluatedWithTheReason) {
  const json c = claim_of(evaluate(compare("ghostly", "ghost", "bad")), "ghostly");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::not_evaluated));
  EXPECT_EQ(c["reason"], "algorithm unwritten not implemented yet");
}

TEST(Verdicts, UntestableClaimCarriesItsReason) {
  const json c =
      claim_of(evaluate(claim("torcs", "kind = \"compare\"\nnot_evaluated = \"no Torcs simulator\"")), "torcs");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::not_evaluated));
  EXPECT_EQ(c["reason"], "no Torcs simulator");
}

TEST(Verdicts, AnalyticChecksDecideAnalyticClaims) {
  const json r = evaluate(claim("ok", "kind = \"analytic\"\ncheck = \"passes\"") +
                          claim("ko", "kind = \"analytic\"\ncheck = \"fails\"") +
                          claim("gone", "kind = \"analytic\"\ncheck = \"absent\""));
  // A check's outcome is its own kind of verdict, counted apart from the empirical claims.
  EXPECT_EQ(claim_of(r, "ok")["verdict"], rp::verdict_text(rp::Verdict::check_passes));
  EXPECT_EQ(claim_of(r, "ko")["verdict"], rp::verdict_text(rp::Verdict::check_fails));
  EXPECT_EQ(claim_of(r, "ok")["evidence"], "check");
  EXPECT_EQ(claim_of(r, "gone")["verdict"], rp::verdict_text(rp::Verdict::not_evaluated));
  EXPECT_EQ(r["summary"]["checks"]["check passes"], 1);
  EXPECT_EQ(r["summary"]["checks"]["check fails"], 1);
  EXPECT_FALSE(r["summary"]["empirical"].contains("reproduced"));
}

TEST(Verdicts, HolmIsAppliedAcrossTheClaimsOfThePaper) {
  // Three comparisons: one overwhelming, two marginal; raw p of the marginal ones below 0.05.
  std::map<std::string, std::vector<double>> data = samples();
  data["s1"] = {10.9, 12.1, 11.0, 12.4, 11.6};
  data["s2"] = {10.0, 11.2, 10.1, 11.5, 10.7};
  data["n1"] = {10.8, 12.0, 11.1, 12.3, 11.5};
  data["n2"] = {10.0, 11.1, 10.2, 11.6, 10.6};
  const json r = evaluate(compare("big", "good", "bad") + compare("m1", "s1", "s2") + compare("m2", "n1", "n2"),
                          "short", data);
  std::vector<double> raw;
  for (const char* id : {"big", "m1", "m2"}) raw.push_back(claim_of(r, id)["rows"][0]["p"].get<double>());
  // Holm by hand: sort ascending, multiply by (m - rank), running maximum, cap at 1.
  std::vector<size_t> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return raw[a] < raw[b]; });
  std::vector<double> adj(3);
  double running = 0;
  for (size_t k = 0; k < 3; ++k) {
    running = std::max(running, std::min(1.0, (3 - k) * raw[order[k]]));
    adj[order[k]] = running;
  }
  const char* ids[] = {"big", "m1", "m2"};
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(claim_of(r, ids[i])["rows"][0]["p_adjusted"].get<double>(), adj[i], 1e-12) << ids[i];
  EXPECT_EQ(r["holm_family_size"], 3);
  // The construction is only a test of Holm if a marginal claim passes raw but not adjusted.
  ASSERT_LT(raw[1], 0.05);
  ASSERT_GT(adj[1], 0.05);
  EXPECT_EQ(claim_of(r, "m1")["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  EXPECT_EQ(claim_of(r, "big")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
}

TEST(Verdicts, FailedRunsGiveInconclusiveNotACrash) {
  std::map<std::string, std::vector<double>> data = samples();
  data["bad"] = {3.0};  // one seed survived
  data.erase("good");   // every run failed
  const json r = evaluate(compare("win", "good", "bad") + compare("other", "s2", "s1"), "short", data);
  const json& c = claim_of(r, "win");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  EXPECT_NE(c["rows"][0]["reason"].get<std::string>().find("too few usable runs"), std::string::npos);
  EXPECT_EQ(r["holm_family_size"], 1);  // the unusable row is not in the family
}

TEST(Verdicts, ValueClaimsUseTheInterval) {
  const std::string inside = claim("inside", R"(kind = "value"
metric = "final_return"
envs = ["E"]
group = "good"
values = { E = 101.0 }
budgets = ["short"])");
  const std::string outside = claim("outside", R"(kind = "value"
metric = "final_return"
envs = ["E"]
group = "good"
values = { E = 4999.2 }
budgets = ["short"])");
  const json r = evaluate(inside + outside);
  EXPECT_EQ(claim_of(r, "inside")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(claim_of(r, "outside")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));
  // The paper's number is shown as written, not as its 17-digit binary neighbour 4999.1999999999998.
  EXPECT_EQ(claim_of(r, "outside")["rows"][0]["label"], "good = 4999.2 (the paper)");
  const json& s = claim_of(r, "inside")["rows"][0]["sample"];
  // The 95% t-interval by hand: mean 101, sd sqrt(5), t_{0.975,4}.
  const double half = boost::math::quantile(boost::math::students_t(4), 0.975) * std::sqrt(5.0) / std::sqrt(5.0);
  EXPECT_NEAR(s["ci95"][0].get<double>(), 101.0 - half, 1e-9);
  EXPECT_NEAR(s["ci95"][1].get<double>(), 101.0 + half, 1e-9);
}

TEST(Verdicts, ThresholdAndLowerIsBetter) {
  const std::string above = claim("above", R"(kind = "threshold"
metric = "final_return"
envs = ["E"]
group = "bad"
op = ">"
bound = 20.3
budgets = ["short"])");
  const std::string below = claim("below", R"(kind = "threshold"
metric = "final_return"
envs = ["E"]
group = "bad"
op = "<"
bound = 20.0
budgets = ["short"])");
  // "lower is better": bad's smaller numbers win.
  const std::string lower = compare("lower", "bad", "good", "direction = \"lower\"\nbudgets = [\"short\"]");
  const json r = evaluate(above + below + lower);
  EXPECT_EQ(claim_of(r, "above")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(claim_of(r, "above")["rows"][0]["label"], "bad > 20.3");
  EXPECT_EQ(claim_of(r, "below")["verdict"], rp::verdict_text(rp::Verdict::not_reproduced));
  EXPECT_EQ(claim_of(r, "lower")["verdict"], rp::verdict_text(rp::Verdict::reproduced));
}

TEST(Verdicts, RankingTestsAdjacentTiers) {
  const json r = evaluate(claim("rank", R"(kind = "ranking"
metric = "final_return"
envs = ["E"]
order = ["good", ["s1", "s2"], "bad"]
budgets = ["short"])"));
  const json& c = claim_of(r, "rank");
  ASSERT_EQ(c["rows"].size(), 4u);  // good>s1, good>s2, s1>bad, s2>bad
  EXPECT_EQ(c["rows"][0]["label"], "good > s1");
  EXPECT_EQ(c["rows"][3]["label"], "s2 > bad");
  // s1 and s2 have means 100.1 and 100.9, good 101.0: good > s2 cannot be significant, so the
  // ranking as a whole is not reproduced, while s1 > bad and s2 > bad are.
  EXPECT_EQ(c["rows"][1]["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
  EXPECT_EQ(c["rows"][2]["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(c["rows"][3]["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::inconclusive));
}

TEST(Verdicts, SensitivityComparesRangesAcrossGroups) {
  const json r = evaluate(claim("stable", R"(kind = "sensitivity"
metric = "final_return"
envs = ["E"]
stable = ["s1", "s2"]
sensitive = ["n1", "n2"]
budgets = ["short"])"));
  const json& c = claim_of(r, "stable");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  const json& row = c["rows"][0];
  // Ranges of the means by hand: s: |100.1 - 100.9| = 0.8; n: |150.1 - 50.1| = 100.
  EXPECT_NEAR(row["range_stable"].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(row["range_sensitive"].get<double>(), 100.0, 1e-9);
  EXPECT_LT(row["p"].get<double>(), 0.01);
}
