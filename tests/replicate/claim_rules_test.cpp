// The claim definitions of reference/SCHEMA.md that decide which rows a budget tests and how: rows
// excluded by a written rule (computed and shown, outside the Holm families), a count claim over
// several `better` groups, margins measured from an origin, and a comparison across envs. Samples
// are synthetic; the expected margins are computed here from their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "tests/support/claims_file.hpp"
#include "replicate/claim_evaluation.hpp"
#include "replicate/reference.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

const std::string kHeader = rlrepro::testing::demo_paper_header("demo") + R"(
[stats]
margin_rule = "10% of the distance from the random policy's return"
[[group]]
name = "hi"
algo = "alpha"
[[group]]
name = "lo"
algo = "alpha"
[[group]]
name = "mid"
algo = "alpha"
[[group]]
name = "top"
algo = "alpha"
[budget.short]
seeds = 5
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["hi", "lo", "mid", "top"]
envs = ["E", "F", "G"]
)";

using Data = std::map<std::string, std::map<std::string, std::vector<double>>>;  // env -> group -> samples

json evaluate(const std::string& claims, const Data& data) {
  const rp::Reference ref = rp::parse_reference(kHeader + claims, "demo.toml", "demo");
  rp::EvaluationContext ctx;
  ctx.budget = "short";
  ctx.has_algo = [](const std::string&) { return true; };
  ctx.samples = [data](const std::string& g, const std::string& env, const rp::MetricSpec&) {
    rp::GroupSample s;
    const auto e = data.find(env);
    if (e == data.end() || !e->second.count(g)) return s;
    s.values = e->second.at(g);
    for (size_t i = 0; i < s.values.size(); ++i) s.seeds.push_back(i);
    return s;
  };
  return rlrepro::testing::as_claims_file(rp::evaluate_claims(ref, ctx));
}

const std::vector<double> kHi = {100, 104, 98, 102, 101}, kLo = {50, 55, 48, 52, 51};
const std::vector<double> kMid = {75, 78, 73, 76, 77}, kTop = {150, 152, 149, 151, 150};

const json& claim_of(const json& r, const std::string& id) {
  for (const auto& c : r["claims"])
    if (c["id"] == id) return c;
  ADD_FAILURE() << "no claim " << id;
  static const json none;
  return none;
}

}  // namespace

TEST(ClaimRules, ExcludedRowsAreShownButLeaveTheHolmFamily) {
  const std::string claims = R"(
[[claim]]
id = "c"
says = "hi beats lo"
where = "Fig. 1"
kind = "compare"
metric = "final_return"
envs = ["E", "F"]
better = "hi"
worse = "lo"
budgets = ["short"]
exclude = [{ budget = "short", envs = ["F"], rule = "R2", reason = "F is barely started at this budget" }]
)";
  const Data data = {{"E", {{"hi", kHi}, {"lo", kLo}}}, {"F", {{"hi", kHi}, {"lo", kLo}}}};
  const json r = evaluate(claims, data);
  EXPECT_EQ(r["holm_family_size"], 1);  // only E's row is tested
  EXPECT_EQ(r["rows_tested"], 1);
  const json& c = claim_of(r, "c");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));  // decided by E alone
  const json& f = c["rows"][1];
  EXPECT_EQ(f["env"], "F");
  EXPECT_EQ(f["verdict"], rp::verdict_text(rp::Verdict::not_at_budget));
  EXPECT_EQ(f["excluded_by"]["rule"], "R2");
  EXPECT_TRUE(f.contains("better"));  // computed and shown
  EXPECT_NE(f["reason"].get<std::string>().find("rule R2 (SCHEMA.md): F is barely started"), std::string::npos);
  EXPECT_NE(c["reason"].get<std::string>().find("not tested at this budget: F hi > lo (R2)"), std::string::npos)
      << c["reason"];
  // An exclusion must give a known rule and a reason.
  std::string bad = claims;
  bad.replace(bad.find("\"R2\""), 4, "\"R9\"");
  EXPECT_THROW(rp::parse_reference(kHeader + bad, "demo.toml", "demo"), rlrepro::Error);
}

TEST(ClaimRules, CountOverSeveralBetterGroupsWinsWhenOneOfThemBeatsEveryWorseGroup) {
  const std::string claims = R"(
[[claim]]
id = "best"
says = "hi or top is best on most tasks"
where = "Sec. 5"
kind = "count"
metric = "final_return"
envs = ["E", "F", "G"]
better = ["hi", "top"]
better_rule = "any"
worse = ["lo", "mid"]
at_least = 2
budgets = ["short"]
)";
  // E: top beats both (hi loses to mid there). F: hi beats both. G: mid beats both hi and top.
  const Data data = {{"E", {{"hi", {60, 62, 59, 61, 60}}, {"top", kTop}, {"lo", kLo}, {"mid", kMid}}},
                     {"F", {{"hi", kHi}, {"top", kMid}, {"lo", kLo}, {"mid", kMid}}},
                     {"G", {{"hi", kLo}, {"top", kLo}, {"lo", kLo}, {"mid", kHi}}}};
  const json c = claim_of(evaluate(claims, data), "best");
  ASSERT_EQ(c["envs_outcome"].size(), 3u);
  EXPECT_EQ(c["envs_outcome"][0]["outcome"], "win");
  EXPECT_EQ(c["envs_outcome"][1]["outcome"], "win");
  EXPECT_EQ(c["envs_outcome"][2]["outcome"], "loss");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));  // 2 wins >= 2
  EXPECT_EQ(c["rows"].size(), 12u);  // 2 better x 2 worse x 3 envs
  // Several better groups need the rule spelled out.
  std::string unspelled = claims;
  unspelled.erase(unspelled.find("better_rule = \"any\"\n"), std::string("better_rule = \"any\"\n").size());
  EXPECT_THROW(rp::parse_reference(kHeader + unspelled, "demo.toml", "demo"), rlrepro::Error);
}

TEST(ClaimRules, RelativeMarginIsMeasuredFromTheOriginAndTheRuleIsOnTheVerdictLine) {
  const std::string claims = R"(
[[claim]]
id = "par"
says = "hi and mid are on a par"
where = "Fig. 2"
kind = "equivalence"
metric = "final_return"
envs = ["E"]
pairs = [["hi", "mid"]]
margin_rel = 0.1
origin = -200.0
budgets = ["short"]
)";
  const json r = evaluate(claims, {{"E", {{"hi", kHi}, {"mid", kMid}}}});
  const json& row = claim_of(r, "par")["rows"][0];
  const double mean = (std::accumulate(kHi.begin(), kHi.end(), 0.0) + std::accumulate(kMid.begin(), kMid.end(), 0.0)) / 10;
  EXPECT_DOUBLE_EQ(row["margin"].get<double>(), 0.1 * std::fabs(mean - (-200.0)));
  EXPECT_NE(row["reason"].get<std::string>().find("[margin rule: 10% of the distance from the random policy's return]"),
            std::string::npos)
      << row["reason"];
  // An origin needs a relative margin to be measured from.
  std::string absolute = claims;
  absolute.replace(absolute.find("margin_rel = 0.1"), 16, "margin = 3.0");
  EXPECT_THROW(rp::parse_reference(kHeader + absolute, "demo.toml", "demo"), rlrepro::Error);
}

TEST(ClaimRules, CompareAcrossEnvsPitsAGroupOnOneEnvAgainstItselfOnOthers) {
  const std::string claims = R"(
[[claim]]
id = "sooner"
says = "converges sooner on E than on F and G"
where = "Fig. 4"
kind = "compare"
metric = "steps_to_converge"
envs = ["E"]
pairs = [["hi", "hi"]]
versus_envs = ["F", "G"]
budgets = ["short"]
)";
  // steps: lower is better by default for steps_to_converge.
  const Data data = {{"E", {{"hi", kLo}}}, {"F", {{"hi", kHi}}}, {"G", {{"hi", kTop}}}};
  const json c = claim_of(evaluate(claims, data), "sooner");
  ASSERT_EQ(c["rows"].size(), 2u);
  EXPECT_EQ(c["rows"][0]["versus_env"], "F");
  EXPECT_EQ(c["rows"][0]["worse"]["env"], "F");
  EXPECT_EQ(c["rows"][0]["better"]["env"], "E");
  EXPECT_EQ(c["rows"][0]["label"], "hi on E < hi on F");
  EXPECT_EQ(c["verdict"], rp::verdict_text(rp::Verdict::reproduced));
  EXPECT_EQ(c["rows"][1]["reason"].get<std::string>().rfind("hi on E significantly lower than hi on G in steps", 0), 0u)
      << c["rows"][1]["reason"];
}
