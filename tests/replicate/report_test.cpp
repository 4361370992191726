// The report writer on a synthetic results file: the claim table rows carry the measured numbers
// (formatted from the samples given) and nothing is reported for claims that were not measured.
#include <gtest/gtest.h>

#include "replicate/reference.hpp"
#include "replicate/report_writer.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

const char* kRef = R"(
[paper]
id = "demo"
title = "The Demo Paper"
seed_file = "demo.txt"
deviations = ["Hopper-v4 instead of Hopper-v2."]
[[group]]
name = "sac"
algo = "sac"
set = { lr = 0.0003 }
source = { lr = "paper Table 1" }
[[group]]
name = "td3"
algo = "td3"
[budget.short]
description = "two hours"
seeds = 3
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["sac", "td3"]
envs = ["Hopper-v4"]
[[claim]]
id = "sac-beats-td3"
says = "SAC beats TD3 on Hopper."
where = "Fig. 2"
kind = "compare"
metric = "final_return"
envs = ["Hopper-v4"]
better = "sac"
worse = "td3"
budgets = ["short"]
[[claim]]
id = "torcs"
says = "Wins on Torcs."
where = "Fig. 3"
kind = "compare"
not_evaluated = "no simulator"
[[context]]
source = "CRL"
protocol = "training return, 1M steps"
algo = "sac"
env = "Hopper-v4"
value = 2310.46
)";

json synthetic_claims() {
  json better = {{"group", "sac"}, {"algo", "sac"}, {"env", "Hopper-v4"}, {"samples", {2000.0, 2100.0, 2200.0}},
                 {"seeds", {0, 1, 2}}, {"n", 3}, {"mean", 2100.0}, {"ci95", {1851.6, 2348.4}},
                 {"excluded", json::array()}};
  json worse = {{"group", "td3"}, {"algo", "td3"}, {"env", "Hopper-v4"}, {"samples", {1000.0, 1010.0}},
                {"seeds", {0, 1}}, {"n", 2}, {"mean", 1005.0}, {"ci95", {941.5, 1068.5}},
                {"excluded", json::array({{{"seed", 2}, {"status", "diverged"}, {"message", "step 50: NaN"}}})}};
  json row = {{"env", "Hopper-v4"}, {"label", "sac > td3"}, {"better", better}, {"worse", worse},
              {"test", "welch_one_sided"}, {"p", 0.0012}, {"p_adjusted", 0.0024}, {"p_opposite", 0.9988},
              {"p_opposite_adjusted", 1.0}, {"family_size", 1}, {"verdict", "reproduced"},
              {"reason", "SAC significantly higher than TD3 on Hopper-v4 in final return, Holm p = 0.0024 of 1"}};
  json c1 = {{"id", "sac-beats-td3"}, {"says", "SAC beats TD3 on Hopper."}, {"where", "Fig. 2"}, {"kind", "compare"},
             {"metric", "final_return"}, {"verdict", "reproduced"}, {"reason", "1 of 1 rows reproduced"},
             {"decidable", true}, {"rows", json::array({row})}, {"note", "'beats' read as a higher final return"},
             {"budgets", {"short"}}, {"groups", {"sac", "td3"}}, {"evidence", "empirical"}};
  json c2 = {{"id", "torcs"}, {"says", "Wins on Torcs."}, {"where", "Fig. 3"}, {"kind", "compare"},
             {"verdict", "not evaluated"}, {"reason", "no simulator"}, {"decidable", false},
             {"rows", json::array()}, {"budgets", json::array()}, {"groups", json::array()}, {"evidence", "empirical"}};
  json c3 = {{"id", "gae-check"}, {"says", "GAE sums the discounted TD errors."}, {"where", "Sec. 2"},
             {"kind", "analytic"}, {"evidence", "check"}, {"verdict", "check passes"},
             {"reason", "check gae passes (3 of 3 parts)"}, {"decidable", false}, {"rows", json::array()},
             {"budgets", json::array()}, {"groups", json::array()}, {"check", "gae"}};
  return {{"paper", "demo"}, {"title", "The Demo Paper"}, {"budget", "short"}, {"commit", "abc123"}, {"dirty", false},
          {"alpha", 0.05}, {"target_power", 0.8},
          {"holm_family_size", 1}, {"rows_tested", 1}, {"rows_decided", 1}, {"final_k", 5},
          {"summary", {{"empirical", {{"reproduced", 1}, {"not evaluated", 1}}}, {"checks", {{"check passes", 1}}}}},
          {"claims", json::array({c1, c2, c3})}};
}

// The file as the report reads it.
rp::ClaimsDocument doc(const json& j) { return rp::read_claims_document(j); }

}  // namespace

TEST(ReportWriter, ClaimTableHoldsTheMeasuredRows) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  in.claims = doc(synthetic_claims());
  in.runs = {{"runs", json::array({{{"group", "td3"}, {"env", "Hopper-v4"}, {"seed", 2}, {"status", "diverged"},
                                    {"message", "step 50: NaN"}, {"wall_s", 36.0}}})},
             {"missing_algos", json::array()}};
  const std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("# The Demo Paper"), std::string::npos);
  EXPECT_NE(md.find("budget **short**"), std::string::npos);
  EXPECT_NE(md.find("`abc123`"), std::string::npos);
  // Half-widths from the intervals given: (2348.4 - 1851.6) / 2 = 248.4, (1068.5 - 941.5) / 2 = 63.5.
  EXPECT_NE(md.find("sac 2100.0 ± 248.4 (3); td3 1005.0 ± 63.5 (2), 1 run(s) left out"), std::string::npos) << md;
  // Both directions' p-values, Holm and raw, the family, and the reason in words.
  EXPECT_NE(md.find("Welch one-sided; claimed: Holm p = 0.0024 (raw 0.0012); opposite: Holm p = 1.0000 (raw 0.9988); "
                    "family 1"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("SAC significantly higher than TD3 on Hopper-v4 in final return, Holm p = 0.0024 of 1"),
            std::string::npos)
      << md;
  // Empirical verdicts and implementation checks apart; the check is not counted as reproduced.
  EXPECT_NE(md.find("## Empirical verdicts\n\n| verdict | claims |\n|---|---|\n| reproduced | 1 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("1 of the 1 tested comparisons are decided"), std::string::npos) << md;
  EXPECT_NE(md.find("## Implementation checks"), std::string::npos) << md;
  EXPECT_NE(md.find("| gae-check | Sec. 2 | **check passes** | check gae passes (3 of 3 parts) |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| sac-beats-td3, Hopper-v4 |"), std::string::npos);
  EXPECT_NE(md.find("| torcs | \"Wins on Torcs.\" (Fig. 3) | — | — | not evaluated | no simulator |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("Hopper-v4 instead of Hopper-v2."), std::string::npos);
  EXPECT_NE(md.find("`lr=3e-04` | paper Table 1"), std::string::npos) << md;
  EXPECT_NE(md.find("diverged — step 50: NaN"), std::string::npos) << md;
  // Context: the field's number beside our measured one.
  EXPECT_NE(md.find("| sac | Hopper-v4 | CRL | training return, 1M steps | 2310.5 | sac 2100.0 ± 248.4 (3) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("make replicate PAPER=demo BUDGET=short"), std::string::npos);
  // The claim's reading is listed; the claim without one is not.
  EXPECT_NE(md.find("- sac-beats-td3: 'beats' read as a higher final return\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("- torcs:"), std::string::npos) << md;
}

TEST(ReportWriter, NothingMeasuredMeansNoNumbers) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  json claims = synthetic_claims();
  claims["claims"].erase(0);  // only the untested claim and the check are left
  in.claims = doc(claims);
  const std::string md = rp::render_report(ref, in);
  // The removed claim's numbers must not appear anywhere.
  for (const char* number : {"2100", "248.4", "1005", "0.0024"}) EXPECT_EQ(md.find(number), std::string::npos) << number;
  EXPECT_NE(md.find("| sac | Hopper-v4 | CRL | training return, 1M steps | 2310.5 | not run at this budget |"),
            std::string::npos)
      << md;
}

TEST(ReportWriter, FormatsMeasurements) {
  rp::Measurement m;
  m.group = "g";
  EXPECT_EQ(rp::format_measurement(m), "g no usable runs");
  m.samples = {12.5};
  m.mean = 12.5;
  EXPECT_EQ(rp::format_measurement(m), "g 12.5 (1)");
}

TEST(ReportWriter, IndexListsEveryPaperAndBudget) {
  rp::IndexEntry e{doc(synthetic_claims()), "demo.md"};
  const std::string md = rp::render_index({e});
  // Empirical columns, the decided rows, then the checks apart.
  EXPECT_NE(md.find("| demo | short | 1 | 0 | 0 | 0 | 1 | 1 of 1 | 1 | 0 | `abc123` | unknown | [demo.md](demo.md) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("rebuilt from its run archive (`runs/<budget>/<paper>/`), without training, by `rlrepro reanalyze`"),
            std::string::npos)
      << md;
  rp::Provenance p;
  p.run_builds = {{"abc123", false, 4}, {"def456", true, 1}};
  p.single_clean_commit = false;
  e.claims.provenance = p;
  EXPECT_NE(rp::render_index({e}).find("| **mixed or dirty:** `abc123` (4), `def456` dirty (1) |"), std::string::npos)
      << rp::render_index({e});
}

json provenance(json run_builds, const std::string& analysis_commit = "abc123", bool analysis_dirty = false) {
  return {{"analysis", {{"commit", analysis_commit}, {"dirty", analysis_dirty}}}, {"run_builds", run_builds},
          {"warnings", json::array()}, {"runs", 5}, {"imported", json::array()}, {"single_clean_commit", true}};
}

rp::ClaimsDocument with_provenance(const json& p) {
  json claims = synthetic_claims();
  claims["provenance"] = p;
  return doc(claims);
}

TEST(ReportWriter, ProvenanceTableWithoutWarningForOneCleanCommit) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  in.claims = with_provenance(provenance(json::array({{{"commit", "abc123"}, {"dirty", false}, {"runs", 5}}})));
  in.report_commit = "abc123";
  in.report_dirty = false;
  const std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("## Provenance"), std::string::npos) << md;
  EXPECT_NE(md.find("| runs read by the verdicts | `abc123` | 5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| this report (`rlrepro report`) | `abc123` | |"), std::string::npos) << md;
  EXPECT_EQ(md.find("Warning"), std::string::npos) << md;
}

TEST(ReportWriter, WarnsWhenRunsComeFromSeveralCommitsOrADirtyTree) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  in.report_commit = "abc123";
  in.report_dirty = false;
  // Two commits, one of them dirty; the warnings the analysis wrote are shown verbatim.
  json two = provenance(json::array({{{"commit", "abc123"}, {"dirty", false}, {"runs", 3}},
                                     {{"commit", "old999"}, {"dirty", true}, {"runs", 2}}}));
  two["warnings"] = {"the runs were made by 2 different commits"};
  in.claims = with_provenance(two);
  std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("| runs read by the verdicts | `old999` (dirty: uncommitted changes) | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("> **Warning — mixed or uncommitted code.** the runs were made by 2 different commits"),
            std::string::npos)
      << md;
  // Runs of one clean commit analysed later by another (from the archive): no warning, said plainly.
  in.claims = with_provenance(provenance(json::array({{{"commit", "old999"}, {"dirty", false}, {"runs", 5}}})));
  md = rp::render_report(ref, in);
  EXPECT_EQ(md.find("Warning"), std::string::npos) << md;
  EXPECT_NE(md.find("Every run comes from the one clean commit above; a later clean commit analysed them"),
            std::string::npos)
      << md;
  // The report written by a dirty build, or by another commit than the analysis.
  in.claims = with_provenance(provenance(json::array({{{"commit", "abc123"}, {"dirty", false}, {"runs", 5}}})));
  in.report_dirty = true;
  EXPECT_NE(rp::render_report(ref, in).find("this report was written by a build with uncommitted changes"),
            std::string::npos);
  in.report_dirty = false;
  in.report_commit = "fff000";
  EXPECT_NE(rp::render_report(ref, in).find("another commit than the one that analysed the runs"), std::string::npos);
  // A results file from before provenance existed says so instead of staying silent.
  in.claims.provenance.reset();
  EXPECT_NE(rp::render_report(ref, in).find("no provenance block"), std::string::npos);
}

TEST(ReportWriter, EquivalenceRowsShowBothGroupsTheMarginAndTheInterval) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  json claims = synthetic_claims();
  json& row = claims["claims"][0]["rows"][0];
  row["first"] = row["better"];
  row["second"] = row["worse"];
  row.erase("better");
  row.erase("worse");
  row["test"] = "tost";
  row["margin"] = 150.0;
  row["effect"] = {{"mean_difference", 1095.0}, {"ci_1m2alpha", {900.0, 1290.0}}};
  in.claims = doc(claims);
  std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("sac 2100.0 ± 248.4 (3); td3 1005.0 ± 63.5 (2), 1 run(s) left out; margin ±150.0; difference "
                    "1095.0, 90% CI [900.0, 1290.0]"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("equivalence, two one-sided Welch tests (TOST); claimed: Holm p = 0.0024"), std::string::npos) << md;
  row["test"] = "noninferiority";
  in.claims = doc(claims);
  md = rp::render_report(ref, in);
  EXPECT_NE(md.find("margin -150.0 (one-sided)"), std::string::npos) << md;
}

TEST(ReportWriter, RuntimeSaysHowManyRunsTheLastReplicateExecuted) {
  const rp::Reference ref = rp::parse_reference(kRef, "demo.toml", "demo");
  rp::ReportInputs in;
  in.claims = doc(synthetic_claims());
  in.runs = {{"runs", json::array({{{"group", "sac"}, {"env", "Hopper-v4"}, {"seed", 0}, {"status", "complete"},
                                    {"wall_s", 120.0}}})},
             {"missing_algos", json::array()}};
  in.execution = {{"wall_s", 3725.0}, {"jobs", 2}, {"host", "vm"}, {"runs_total", 80}, {"runs_executed", 78}};
  std::string md = rp::render_report(ref, in);
  EXPECT_NE(md.find("the last `rlrepro replicate` ran 78 of the 80 runs and took 1h 02m with --jobs 2 on vm"),
            std::string::npos)
      << md;
  in.execution["runs_executed"] = 80;  // a replicate that ran the whole grid says only how long it took
  md = rp::render_report(ref, in);
  EXPECT_NE(md.find("the last `rlrepro replicate` took 1h 02m with --jobs 2 on vm"), std::string::npos) << md;
  // A resume that found every run complete ran nothing: its 0 s and job count describe no run.
  in.execution["runs_executed"] = 0;
  in.execution["wall_s"] = 0.0;
  in.execution["jobs"] = 1;
  md = rp::render_report(ref, in);
  EXPECT_NE(md.find("the last `rlrepro replicate` found all 80 runs complete and ran none."), std::string::npos) << md;
  EXPECT_EQ(md.find("took 0s"), std::string::npos) << md;
}
