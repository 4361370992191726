// Grid expansion and the content hash that names run folders.
#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "replicate/reference.hpp"
#include "replicate/run_grid.hpp"
#include "replicate/spec_hash.hpp"
#include "tests/support/demo_reference.hpp"

namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

const std::string kFile = rlrepro::testing::demo_paper_header("demo") + rlrepro::testing::kDemoGroups + R"(
[budget.short]
seeds = 3
steps = 500
eval_every = 100
eval_episodes = 2
[[budget.short.grid]]
groups = ["a", "a-copy", "b", "ghost"]
envs = ["E1", "E2"]
[[budget.short.grid]]
groups = ["b"]
envs = ["E3"]
seeds = [10]
env_options = { k = 0.5 }
[[budget.short.override]]
groups = ["a", "a-copy"]
set = { start = 7 }
source = "short only"
)";

}  // namespace

TEST(SpecHash, FnvTestVectors) {
  // Published FNV-1a 64-bit test vectors (Fowler/Noll/Vo reference).
  EXPECT_EQ(rp::fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(rp::fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(rp::fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(SpecHash, SameSpecSameHashAndEveryFieldMatters) {
  rlrepro::TrainSpec s;
  s.algo = "sac";
  s.env = "Hopper-v4";
  s.seed = 3;
  s.steps = 1000;
  s.eval_every = 100;
  s.eval_episodes = 5;
  s.checkpoint_every = 0;
  s.overrides = {"lr=0.001"};
  const json params = {{"lr", 0.001}, {"gamma", 0.99}};
  const std::string h = rp::spec_hash(s, params);
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(h, rp::spec_hash(s, params));
  rlrepro::TrainSpec copy = s;
  EXPECT_EQ(h, rp::spec_hash(copy, json{{"gamma", 0.99}, {"lr", 0.001}}));  // key order is canonical

  std::set<std::string> hashes = {h};
  auto differs = [&](rlrepro::TrainSpec t, json p, const char* what) {
    const std::string x = rp::spec_hash(t, p);
    EXPECT_TRUE(hashes.insert(x).second) << what << " did not change the hash";
  };
  auto t = s;
  t.algo = "td3";
  differs(t, params, "algo");
  t = s;
  t.env = "Walker2d-v4";
  differs(t, params, "env");
  t = s;
  t.seed = 4;
  differs(t, params, "seed");
  t = s;
  t.steps = 1001;
  differs(t, params, "steps");
  t = s;
  t.eval_every = 50;
  differs(t, params, "eval_every");
  t = s;
  t.eval_episodes = 6;
  differs(t, params, "eval_episodes");
  t = s;
  t.checkpoint_every = 500;
  differs(t, params, "checkpoint_every");
  t = s;
  t.env_options["x"] = 1.0;
  differs(t, params, "env_options");
  t = s;
  t.overrides.push_back("tau=0.01");
  differs(t, params, "overrides");
  t = s;
  t.config_file = "a.toml";
  differs(t, params, "config_file");
  differs(s, json{{"lr", 0.001}, {"gamma", 0.98}}, "a resolved default");
}

TEST(RunGrid, ExpandsGroupsEnvsSeedsWithOverrides) {
  const rp::Reference ref = rp::parse_reference(kFile, "demo.toml", "demo");
  const rp::GridPlan plan = rp::expand_grid(ref, "short", "/runs", rlrepro::testing::demo_registry());
  // (a, a-copy, b) x (E1, E2) x 3 seeds + b x E3 x 1 seed; ghost is skipped.
  EXPECT_EQ(plan.runs.size(), 3u * 2 * 3 + 1);
  EXPECT_EQ(plan.missing_algos, std::vector<std::string>{"not-written-yet"});
  EXPECT_EQ(plan.skipped_groups, std::vector<std::string>{"ghost"});
  std::set<std::tuple<std::string, std::string, uint64_t>> cells;
  for (const auto& r : plan.runs) {
    cells.insert({r.group, r.env, r.seed});
    EXPECT_EQ(r.spec.seed, r.seed);
    EXPECT_EQ(r.spec.env, r.env);
    EXPECT_EQ(r.dir, std::filesystem::path("/runs/demo") / r.hash);
    if (r.group == "a") {
      EXPECT_EQ(r.spec.overrides, (std::vector<std::string>{"lr=0.001", "start=7"}));
    }
    if (r.group == "b") {
      EXPECT_TRUE(r.spec.overrides.empty());
    }
    if (r.env == "E3") {
      EXPECT_EQ(r.seed, 10u);
      EXPECT_EQ(r.spec.env_options.at("k"), 0.5);
    } else {
      EXPECT_EQ(r.spec.steps, 500);
      EXPECT_TRUE(r.spec.env_options.empty());
    }
  }
  EXPECT_EQ(cells.size(), plan.runs.size());
  // a and a-copy are the same experiment: one run each cell, shared.
  EXPECT_EQ(plan.unique_runs().size(), 2u * 2 * 3 + 1);
}

TEST(RunGrid, BadOverrideNamesTheGroup) {
  const rp::Reference ref = rp::parse_reference(kFile, "demo.toml", "demo");
  rp::RegistryView v = rlrepro::testing::demo_registry();
  v.resolve = [](const rlrepro::TrainSpec& s) -> json {
    for (const auto& o : s.overrides)
      if (o.rfind("start=", 0) == 0) rlrepro::fail("alpha: unknown parameter 'start'");
    return json::object();
  };
  try {
    rp::expand_grid(ref, "short", "/runs", v);
    FAIL() << "accepted a bad override";
  } catch (const rlrepro::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("group 'a'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("start"), std::string::npos) << msg;
    EXPECT_NE(msg.find("demo.toml:"), std::string::npos) << msg;
  }
}

TEST(RunGrid, LiveRegistryHashesResolvedParameters) {
  // The random baseline exists in every build; an unknown --set key must be caught before running.
  const std::string text = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "r"
algo = "random"
[budget.smoke]
seeds = 2
steps = 10
eval_every = 5
eval_episodes = 1
[[budget.smoke.grid]]
groups = ["r"]
envs = ["Pendulum-v1"]
)";
  const rp::Reference ref = rp::parse_reference(text, "demo.toml", "demo");
  const rp::GridPlan plan = rp::expand_grid(ref, "smoke", "/runs");
  ASSERT_EQ(plan.runs.size(), 2u);
  EXPECT_NE(plan.runs[0].hash, plan.runs[1].hash);
  EXPECT_EQ(plan.runs[0].hash, rp::expand_grid(ref, "smoke", "/elsewhere").runs[0].hash);
}
