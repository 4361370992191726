// The report's rliable summaries on a fixed example, against rliable's definitions worked by hand
// (rliable library.py / metrics.py: aggregate_iqm = scipy.stats.trim_mean(all scores, 0.25);
// aggregate_mean = mean over tasks of the task means; probability_of_improvement = mean over tasks
// of P(X > Y) + 0.5 P(X = Y); score distribution = fraction of runs strictly above tau).
#include <gtest/gtest.h>

#include "replicate/aggregate_summary.hpp"
#include "replicate/reference.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

// Two tasks with random returns 0 and 10. Task T1: a = {10, 20, 30, 40} (mean 25), b = {0, 10, 10, 20}
// (mean 10): best 25, so a normalises to {0.4, 0.8, 1.2, 1.6}, b to {0, 0.4, 0.4, 0.8}. Task T2:
// a = {10, 30, 50, 70} (mean 40), b = {60, 70, 80, 90} (mean 75): best 75, span 65, so a -> {0,
// 20, 40, 60}/65, b -> {50, 60, 70, 80}/65.
const std::string kPaper = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "a"
algo = "alpha"
[[group]]
name = "b"
algo = "alpha"
[budget.short]
seeds = 4
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["a", "b"]
envs = ["T1", "T2", "T3"]
[[claim]]
id = "a-beats-b"
says = "a beats b"
where = "Fig. 1"
kind = "compare"
metric = "final_return"
envs = ["T1", "T2"]
better = "a"
worse = "b"
budgets = ["short"]
[normalization]
random = { "T1" = 0.0, "T2" = 10.0 }
source = "by hand"
)";

rp::GroupSample sample(const std::string& g, const std::string& env, const rp::MetricSpec&) {
  rp::GroupSample s;
  if (env == "T1") s.values = g == "a" ? std::vector<double>{10, 20, 30, 40} : std::vector<double>{0, 10, 10, 20};
  if (env == "T2") s.values = g == "a" ? std::vector<double>{10, 30, 50, 70} : std::vector<double>{60, 70, 80, 90};
  for (size_t i = 0; i < s.values.size(); ++i) s.seeds.push_back(i);
  return s;
}

// The summary as claims.json's "aggregates" holds it.
json summary_json(const rp::Reference& ref, int resamples, int profile_resamples) {
  json out = json::array();
  for (const auto& block : rp::aggregate_summary(ref, "short", sample, resamples, profile_resamples))
    out.push_back(rp::to_json(block));
  return out;
}

}  // namespace

TEST(AggregateSummary, MatchesRliableDefinitionsOnAFixedExample) {
  const rp::Reference ref = rp::parse_reference(kPaper, "demo.toml", "demo");
  const json out = summary_json(ref, 2000, 200);
  ASSERT_EQ(out.size(), 1u);
  const json& a = out[0];
  EXPECT_EQ(a["tasks"], (json{"T1", "T2"}));  // T3 has no random return: not a task of the summary
  EXPECT_DOUBLE_EQ(a["anchors"][0]["best"].get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(a["anchors"][1]["best"].get<double>(), 75.0);
  // a's 8 normalised scores sorted: 0, 0.308, 0.4, 0.615, 0.8, 0.923, 1.2, 1.6; trim_mean cuts 2 at
  // each end: mean of {0.4, 20/65*2=0.615, 0.8, 60/65=0.923}.
  const double iqm_a = (0.4 + 40.0 / 65 + 0.8 + 60.0 / 65) / 4;
  EXPECT_NEAR(a["per_group"][0]["iqm"]["estimate"].get<double>(), iqm_a, 1e-12);
  const double mean_a = (1.0 + (120.0 / 65) / 4) / 2;  // task means: 1.0 and 30/65
  EXPECT_NEAR(a["per_group"][0]["mean"]["estimate"].get<double>(), mean_a, 1e-12);
  // b: task means 0.4 and 1.0.
  EXPECT_NEAR(a["per_group"][1]["mean"]["estimate"].get<double>(), 0.7, 1e-12);
  // P(a > b) over the 16 pairs of each task, ties counting a half. T1: a = 0.4 beats b = 0 and ties
  // the two 0.4s (2); a = 0.8 beats three and ties one (3.5); 1.2 and 1.6 beat all four (4 + 4):
  // 13.5 / 16. T2: only a = 60/65 beats b = 50/65 and ties b = 60/65: 1.5 / 16. Mean: 15 / 32.
  ASSERT_EQ(a["probability_of_improvement"].size(), 1u);
  EXPECT_NEAR(a["probability_of_improvement"][0]["poi"]["estimate"].get<double>(), 15.0 / 32, 1e-12);
  // Profile of b at tau = 0.5 (index 10): runs strictly above 0.5: 0.8 (T1) and all four of T2 = 5 of 8.
  EXPECT_NEAR(a["per_group"][1]["profile"]["fraction"][10].get<double>(), 5.0 / 8, 1e-12);
  // Seeded: the same numbers twice.
  EXPECT_EQ(summary_json(ref, 2000, 200).dump(), out.dump());
}

TEST(AggregateSummary, NoNormalisationNoSummary) {
  std::string text = kPaper.substr(0, kPaper.find("[normalization]"));
  const rp::Reference ref = rp::parse_reference(text, "demo.toml", "demo");
  EXPECT_TRUE(rp::aggregate_summary(ref, "short", sample, 100, 10).empty());
}
