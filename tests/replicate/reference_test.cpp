// The reference-file loader: a valid file, the repository's own files, and every kind of malformed
// file naming file, line and key. Expected line numbers are found by searching the test's own text
// for the offending line, so they do not depend on the loader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "replicate/engine.hpp"
#include "replicate/reference.hpp"

namespace rp = rlrepro::replicate;

namespace {

const char* kValid = R"(
[paper]
id = "demo"
title = "A demo paper"
seed_file = "demo.txt"
deviations = ["v4 envs instead of v2"]

[stats]
alpha = 0.05
final_k = 3

[[group]]
name = "fast"
algo = "random"
set = { hidden = [64, 64], lr = 0.0003, auto_alpha = true }
source = { hidden = "paper Sec. 5", lr = "paper Table 1", auto_alpha = "SAC paper" }

[[group]]
name = "slow"
algo = "random"

[budget.short]
seeds = 3
steps = 1000
eval_every = 100
eval_episodes = 2
[[budget.short.grid]]
groups = ["fast", "slow"]
envs = ["Pendulum-v1"]
[[budget.short.override]]
groups = ["fast"]
set = { start_steps = 10 }
source = "short only"

[budget.smoke]
seeds = [4, 7]
steps = 100
eval_every = 50
eval_episodes = 1
[[budget.smoke.grid]]
groups = ["fast"]
envs = ["Pendulum-v1", "CartPole-v1"]
steps = 60

[[claim]]
id = "fast-beats-slow"
says = "Fast beats slow."
where = "Fig. 1"
kind = "compare"
metric = "final_return"
envs = ["Pendulum-v1"]
better = "fast"
worse = "slow"
budgets = ["short"]

[[claim]]
id = "torcs"
says = "Wins on Torcs."
where = "Fig. 3"
kind = "compare"
not_evaluated = "no simulator"

[[claim]]
id = "gap"
says = "A bound."
where = "Sec. 3"
kind = "analytic"
check = "sparse-operator"

[[claim]]
id = "value-fast"
says = "Fast reaches 100."
where = "Table 1"
kind = "value"
metric = "max_return"
envs = ["Pendulum-v1"]
group = "fast"
values = { "Pendulum-v1" = 100.0 }
budgets = ["short"]

[[paper_number]]
where = "Table 1"
what = "max return"
algo = "fast"
env = "Pendulum-v1"
value = 100.0
std = 5.0

[[context]]
source = "CRL"
protocol = "training return"
algo = "fast"
env = "Pendulum-v1"
value = 90.0
)";

// 1-based line of the first line containing `needle` (after `after` when given).
int line_of(const std::string& text, const std::string& needle, const std::string& after = "") {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool armed = after.empty();
  while (std::getline(in, line)) {
    ++n;
    if (!armed && line.find(after) != std::string::npos) armed = true;
    if (armed && line.find(needle) != std::string::npos) return n;
  }
  ADD_FAILURE() << "test text has no line with " << needle;
  return -1;
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The loader's message for `text`, which must be rejected.
std::string error_of(const std::string& text) {
  try {
    rp::parse_reference(text, "demo.toml", "demo");
  } catch (const rlrepro::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "the malformed file was accepted";
  return "";
}

void expect_names(const std::string& msg, int line, const std::string& key) {
  EXPECT_NE(msg.find("demo.toml:" + std::to_string(line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << msg;
}

}  // namespace

TEST(Reference, ValidFileParsesEveryField) {
  const rp::Reference r = rp::parse_reference(kValid, "demo.toml", "demo");
  EXPECT_EQ(r.id, "demo");
  EXPECT_EQ(r.deviations.size(), 1u);
  EXPECT_EQ(r.stats.final_k, 3);
  ASSERT_EQ(r.groups.size(), 2u);
  const auto& fast = r.group("fast");
  ASSERT_EQ(fast.settings.size(), 3u);
  // toml++ tables iterate sorted by key.
  EXPECT_EQ(fast.settings[0].key, "auto_alpha");
  EXPECT_EQ(fast.settings[0].value, "true");
  EXPECT_EQ(fast.settings[1].value, "64,64");
  EXPECT_EQ(std::stod(fast.settings[2].value), 0.0003);  // shortest text that round-trips
  EXPECT_EQ(fast.settings[2].source, "paper Table 1");
  ASSERT_EQ(r.budgets.size(), 2u);
  EXPECT_EQ(r.budgets[0].name, "short");  // file order, not key order
  const auto& smoke = r.budget("smoke");
  EXPECT_EQ(smoke.grid[0].seeds, (std::vector<uint64_t>{4, 7}));
  EXPECT_EQ(smoke.grid[0].steps, 60);          // the block's own value
  EXPECT_EQ(smoke.grid[0].eval_every, 50);     // the budget's default
  EXPECT_EQ(r.budget("short").grid[0].seeds, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(r.budget("short").overrides[0].settings[0].source, "short only");
  ASSERT_EQ(r.claims.size(), 4u);
  EXPECT_EQ(r.claims[0].test, "welch_one_sided");
  EXPECT_EQ(r.claims[0].direction, rp::Direction::higher);
  EXPECT_EQ(r.claims[0].pairs.size(), 1u);
  EXPECT_EQ(r.claims[1].not_evaluated, "no simulator");
  EXPECT_EQ(r.claims[2].check, "sparse-operator");
  EXPECT_EQ(r.claims[3].test, "ci_contains");
  EXPECT_EQ(r.paper_numbers.size(), 1u);
  EXPECT_EQ(r.context.size(), 1u);
}

TEST(Reference, TomlSyntaxErrorNamesFileAndLine) {
  const std::string bad = replace(kValid, "title = \"A demo paper\"", "title = \"A demo paper");
  const std::string msg = error_of(bad);
  EXPECT_NE(msg.find("demo.toml:" + std::to_string(line_of(bad, "title = "))), std::string::npos) << msg;
}

TEST(Reference, UnknownKeyNamesLineAndKey) {
  const std::string bad = replace(kValid, "metric = \"final_return\"", "metric = \"final_return\"\nmetirc = \"auc\"");
  expect_names(error_of(bad), line_of(bad, "metirc"), "metirc");
}

TEST(Reference, MissingRequiredKeyNamesTheTableAndKey) {
  const std::string bad = replace(kValid, "says = \"Fast beats slow.\"\n", "");
  expect_names(error_of(bad), line_of(bad, "[[claim]]"), "says");
}

TEST(Reference, WrongTypeNamesLineAndKey) {
  const std::string bad = replace(kValid, "steps = 1000", "steps = \"1000\"");
  expect_names(error_of(bad), line_of(bad, "steps = \"1000\""), "budget.short.steps");
}

TEST(Reference, SettingWithoutSourceIsRejected) {
  const std::string bad = replace(kValid, "lr = \"paper Table 1\", ", "");
  const std::string msg = error_of(bad);
  expect_names(msg, line_of(bad, "set = { hidden"), "set.lr");
  EXPECT_NE(msg.find("source"), std::string::npos) << msg;
}

TEST(Reference, UnknownGroupInAClaim) {
  const std::string bad = replace(kValid, "worse = \"slow\"", "worse = \"slower\"");
  const std::string msg = error_of(bad);
  expect_names(msg, line_of(bad, "[[claim]]"), "slower");
}

TEST(Reference, UnknownGroupInAGrid) {
  const std::string bad = replace(kValid, "groups = [\"fast\", \"slow\"]", "groups = [\"fast\", \"slwo\"]");
  expect_names(error_of(bad), line_of(bad, "[[budget.short.grid]]"), "slwo");
}

TEST(Reference, ClaimBudgetWithoutItsRunsIsRejected) {
  // smoke runs only "fast", so a claim comparing fast and slow cannot be decided there.
  const std::string bad = replace(kValid, "budgets = [\"short\"]\n\n[[claim]]\nid = \"torcs\"",
                                  "budgets = [\"short\", \"smoke\"]\n\n[[claim]]\nid = \"torcs\"");
  const std::string msg = error_of(bad);
  expect_names(msg, line_of(bad, "[[claim]]"), "budgets");
  EXPECT_NE(msg.find("slow"), std::string::npos) << msg;
}

TEST(Reference, UnknownBudgetInAClaim) {
  const std::string bad = replace(kValid, "budgets = [\"short\"]\n\n[[claim]]\nid = \"torcs\"",
                                  "budgets = [\"long\"]\n\n[[claim]]\nid = \"torcs\"");
  expect_names(error_of(bad), line_of(bad, "[[claim]]"), "long");
}

TEST(Reference, BadKindMetricAndTest) {
  {
    const std::string bad = replace(kValid, "kind = \"compare\"\nmetric", "kind = \"comparison\"\nmetric");
    expect_names(error_of(bad), line_of(bad, "kind = \"comparison\""), "kind");
  }
  {
    const std::string bad = replace(kValid, "metric = \"final_return\"", "metric = \"final_score\"");
    expect_names(error_of(bad), line_of(bad, "final_score"), "metric");
  }
  {
    const std::string bad = replace(kValid, "worse = \"slow\"", "worse = \"slow\"\ntest = \"ci_contains\"");
    expect_names(error_of(bad), line_of(bad, "test = \"ci_contains\""), "test");
  }
}

TEST(Reference, DuplicateIdsAndWrongPaperId) {
  {
    const std::string bad = replace(kValid, "id = \"torcs\"", "id = \"gap\"");
    const std::string msg = error_of(bad);
    EXPECT_NE(msg.find("gap"), std::string::npos) << msg;
    EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
  }
  {
    const std::string bad = replace(kValid, "id = \"demo\"", "id = \"other\"");
    expect_names(error_of(bad), line_of(bad, "id = \"other\""), "paper.id");
  }
}

TEST(Reference, ValueClaimMustCoverItsEnvs) {
  const std::string bad = replace(kValid, "values = { \"Pendulum-v1\" = 100.0 }", "values = { \"CartPole-v1\" = 100.0 }");
  expect_names(error_of(bad), line_of(bad, "values = {"), "values");
}

TEST(Reference, RepositoryReferenceFilesLoad) {
  const auto source = rp::locate_source_dir();
  const auto papers = rp::list_papers(source);
  ASSERT_FALSE(papers.empty());
  for (const auto& id : papers) {
    SCOPED_TRACE(id);
    EXPECT_NO_THROW(rp::load_reference(source / "reference" / (id + ".toml")));
  }
  const rp::Reference spac = rp::load_reference(source / "reference" / "spac.toml");
  std::vector<std::string> ids;
  for (const auto& c : spac.claims) ids.push_back(c.id);
  for (const std::string want : {"fig1b-multigoal-higher", "fig1d-repulsive-higher", "fig2-higher-than-sac",
                                 "fig2-beats-ddpg-ppo", "fig3a-torcs-features", "fig4-higher-at-every-coefficient",
                                 "fig4-less-sensitive", "theory-sparse-gap", "theory-soft-gap", "theory-sparse-support"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), want), ids.end()) << want;
  for (const std::string b : {"smoke", "short", "full"}) EXPECT_TRUE(spac.has_budget(b)) << b;
}

TEST(Reference, SchemaExampleParses) {
  // The example in reference/SCHEMA.md must stay a valid file.
  const auto source = rp::locate_source_dir();
  std::ifstream in(source / "reference" / "SCHEMA.md");
  std::stringstream all;
  all << in.rdbuf();
  const std::string doc = all.str();
  const size_t start = doc.find("```toml\n");
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("```", start + 8);
  ASSERT_NE(end, std::string::npos);
  const rp::Reference r = rp::parse_reference(doc.substr(start + 8, end - start - 8), "SCHEMA.md example", "example");
  EXPECT_EQ(r.claims.size(), 5u);
  EXPECT_EQ(r.claims[1].kind, rp::ClaimKind::equivalence);
  EXPECT_EQ(r.claims[2].kind, rp::ClaimKind::count);
  EXPECT_EQ(r.budgets.size(), 2u);
}

// Sequential budgets (SCHEMA.md, "Sequential budgets"): `like` copies the grid and overrides, the
// stages' seeds follow the block's own, and malformed designs are rejected with their key.
TEST(Reference, SequentialBudgetIsLikeItsBaseWithStagesOfSeeds) {
  const std::string seq = replace(kValid, "[budget.smoke]", R"([budget.staged]
like = "short"
[budget.staged.sequential]
n = 3
K = 4
spending = "linear"
seed = 7

[budget.smoke])");
  const rp::Reference ref = rp::parse_reference(seq, "demo.toml", "demo");
  const rp::Budget& b = ref.budget("staged");
  ASSERT_TRUE(b.sequential);
  EXPECT_EQ(b.sequential->n, 3);
  EXPECT_EQ(b.sequential->K, 4);
  EXPECT_EQ(b.sequential->spending, "linear");
  EXPECT_EQ(b.sequential->seed, 7u);
  EXPECT_EQ(b.claims_budget(), "short");
  ASSERT_EQ(b.grid.size(), 1u);
  EXPECT_EQ(b.grid[0].groups, ref.budget("short").grid[0].groups);
  EXPECT_EQ(b.overrides.size(), 1u);
  EXPECT_EQ(b.stage_seeds(b.grid[0], 0), (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(b.stage_seeds(b.grid[0], 1), (std::vector<uint64_t>{3, 4, 5}));
  EXPECT_EQ(b.stage_seeds(b.grid[0], 3), (std::vector<uint64_t>{9, 10, 11}));

  // n must equal the blocks' seeds (they are stage 1).
  EXPECT_NE(error_of(replace(seq, "n = 3", "n = 4")).find("sequential design runs n = 4"), std::string::npos);
  expect_names(error_of(replace(seq, "K = 4", "K = 1")), line_of(replace(seq, "K = 4", "K = 1"), "K = 1"), "K");
  const std::string bad_spending = replace(seq, "spending = \"linear\"", "spending = \"pocock\"");
  expect_names(error_of(bad_spending), line_of(bad_spending, "pocock"), "spending");
  EXPECT_NE(error_of(replace(seq, "like = \"short\"", "like = \"nope\"")).find("no other budget 'nope'"), std::string::npos);
  EXPECT_NE(error_of(replace(seq, "like = \"short\"", "like = \"short\"\nsteps = 5")).find("give none of its own"),
            std::string::npos);
}
