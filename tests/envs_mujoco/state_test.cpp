// save_state/load_state: a mid-episode continuation is bit-identical (observations, rewards,
// flags, info, and the episodes started by later resets), and malformed states are rejected.
#include <gtest/gtest.h>

#include <vector>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

struct Record {
  std::vector<Vec> obs;
  std::vector<double> rewards;
  std::vector<int> flags;
  std::vector<double> info;
};

// M steps with the given actions, resetting (without a seed) after each episode end.
Record run(Env& env, const std::vector<Vec>& actions) {
  Record rec;
  for (const Vec& a : actions) {
    const auto r = env.step(a);
    rec.obs.push_back(r.obs);
    rec.rewards.push_back(r.reward);
    rec.flags.push_back(int(r.terminated) * 2 + int(r.truncated));
    for (const auto& [k, v] : r.info) rec.info.push_back(v);
    if (r.terminated || r.truncated) rec.obs.push_back(env.reset());
  }
  return rec;
}

TEST(MujocoState, MidEpisodeContinuationIsBitIdentical) {
  for (const char* name : test::kAllMujocoEnvs) {
    SCOPED_TRACE(name);
    EnvOptions opts;
    if (std::string(name) == "Ant-v4") opts.set("use_contact_forces", 1);
    auto env = test::make_mujoco(name, opts);
    Rng rng(11);
    env->reset(11);
    std::vector<Vec> first, second;
    for (int t = 0; t < 25; ++t) first.push_back(test::uniform_action(*env, rng));
    for (int t = 0; t < 40; ++t) second.push_back(test::uniform_action(*env, rng));
    run(*env, first);
    const std::string state = env->save_state();
    const Record expected = run(*env, second);

    auto fresh = test::make_mujoco(name, opts);
    fresh->load_state(state);
    const Record got = run(*fresh, second);
    ASSERT_EQ(got.obs.size(), expected.obs.size());
    for (size_t i = 0; i < got.obs.size(); ++i) ASSERT_EQ(got.obs[i], expected.obs[i]) << i;
    EXPECT_EQ(got.rewards, expected.rewards);
    EXPECT_EQ(got.flags, expected.flags);
    EXPECT_EQ(got.info, expected.info);
  }
}

TEST(MujocoState, RawBenchmarkLeavesTheEpisodeUntouched) {
  // bench_raw_steps_per_s drives the env itself to record a trajectory; the episode in progress
  // must continue exactly as if it had not been called.
  auto a = test::make_mujoco("Hopper-v4");
  auto b = test::make_mujoco("Hopper-v4");
  Rng rng(5);
  a->reset(5);
  b->reset(5);
  std::vector<Vec> actions;
  for (int t = 0; t < 30; ++t) actions.push_back(test::uniform_action(*a, rng));
  run(*a, std::vector<Vec>(actions.begin(), actions.begin() + 10));
  run(*b, std::vector<Vec>(actions.begin(), actions.begin() + 10));
  EXPECT_GT(a->bench_raw_steps_per_s(200), 0.0);
  const std::vector<Vec> rest(actions.begin() + 10, actions.end());
  const Record ra = run(*a, rest), rb = run(*b, rest);
  EXPECT_EQ(ra.rewards, rb.rewards);
  ASSERT_EQ(ra.obs.size(), rb.obs.size());
  for (size_t i = 0; i < ra.obs.size(); ++i) EXPECT_EQ(ra.obs[i], rb.obs[i]) << i;
  EXPECT_EQ(a->episode_step(), b->episode_step());
}

TEST(MujocoState, RejectsStatesOfOtherEnvsAndGarbage) {
  auto hopper = test::make_mujoco("Hopper-v4");
  auto walker = test::make_mujoco("Walker2d-v4");
  hopper->reset(1);
  const std::string s = hopper->save_state();
  try {
    walker->load_state(s);
    FAIL() << "loading a Hopper state into Walker2d must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Hopper-v4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hopper->load_state("nonsense"), Error);
  EXPECT_THROW(hopper->load_state(s.substr(0, s.size() - 1)), Error);
  EXPECT_THROW(hopper->load_state(s + "x"), Error);
}

}  // namespace
}  // namespace rlrepro
