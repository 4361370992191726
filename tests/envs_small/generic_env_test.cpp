// The conventions every small env keeps: determinism per seed, bit-identical continuation after
// save/load_state, clear errors on bad actions and unknown options, the nominal start at
// reset_noise_scale = 0, no stepping past the end.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "envs/registry.hpp"

namespace rlrepro {
namespace {

const std::vector<std::string> kSmallEnvs = {"Pendulum-v1",         "CartPole-v1",     "MultiGoal-v0",
                                             "MultiGoalRepulsive-v0", "MinAtar-Breakout-v0", "MinAtar-Pong-v0",
                                             "MinAtar-Boxing-v0"};

Vec random_action(const Space& s, Rng& rng) {
  if (s.is_discrete()) return Vec::Constant(1, double(rng.uniform_int(s.n)));
  Vec a(s.flat_dim());
  for (int i = 0; i < a.size(); ++i) a[i] = rng.uniform(s.low[i], s.high[i]);
  return a;
}

struct Trace {
  std::vector<Vec> obs;
  std::vector<double> rewards;
  std::vector<int> flags;
};

// Steps with seeded random actions, resetting (unseeded) when an episode ends.
Trace run(Env& env, Rng& rng, int steps) {
  Trace t;
  for (int i = 0; i < steps; ++i) {
    const auto r = env.step(random_action(env.action_space(), rng));
    t.obs.push_back(r.obs);
    t.rewards.push_back(r.reward);
    t.flags.push_back(r.terminated * 2 + r.truncated);
    if (r.terminated || r.truncated) t.obs.push_back(env.reset());
  }
  return t;
}

class SmallEnv : public ::testing::TestWithParam<std::string> {};

TEST_P(SmallEnv, RegisteredAndSpacesConsistent) {
  auto env = make_env(GetParam());
  EXPECT_EQ(env->name(), GetParam());
  EXPECT_EQ(env->reset(0).size(), env->observation_space().flat_dim());
  EXPECT_GT(env->max_episode_steps(), 0);
  EXPECT_GT(env->dt(), 0);
}

TEST_P(SmallEnv, DeterministicPerSeed) {
  auto a = make_env(GetParam()), b = make_env(GetParam());
  EXPECT_EQ(a->reset(42), b->reset(42));
  Rng ra(3), rb(3);
  const Trace ta = run(*a, ra, 300), tb = run(*b, rb, 300);
  EXPECT_EQ(ta.obs, tb.obs);
  EXPECT_EQ(ta.rewards, tb.rewards);
  EXPECT_EQ(ta.flags, tb.flags);
}

TEST_P(SmallEnv, SaveLoadContinuesBitIdentically) {
  auto a = make_env(GetParam());
  a->reset(17);
  Rng rng(5);
  run(*a, rng, 37);
  const std::string state = a->save_state();
  Rng rng_b = rng;
  const Trace ta = run(*a, rng, 250);
  auto b = make_env(GetParam());
  b->reset(999);  // a different episode, overwritten by the load
  b->load_state(state);
  const Trace tb = run(*b, rng_b, 250);
  EXPECT_EQ(ta.obs, tb.obs);
  EXPECT_EQ(ta.rewards, tb.rewards);
  EXPECT_EQ(ta.flags, tb.flags);
}

TEST_P(SmallEnv, LoadingAnotherEnvsStateIsAnError) {
  auto env = make_env(GetParam());
  const std::string other = make_env(GetParam() == "CartPole-v1" ? "Pendulum-v1" : "CartPole-v1")->save_state();
  EXPECT_THROW(env->load_state(other), Error);
}

void expect_error(Env& env, const Vec& action, const std::string& needle) {
  try {
    env.step(action);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(env.name() + " step 4"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
  }
}

TEST_P(SmallEnv, BadActionsAreClearErrors) {
  auto env = make_env(GetParam(), EnvOptions({{"reset_noise_scale", 0.0}}));
  env->reset(0);
  Rng rng(1);
  for (int i = 0; i < 3; ++i) env->step(Vec::Zero(env->action_space().flat_dim()));
  const int dim = env->action_space().flat_dim();
  expect_error(*env, Vec::Zero(dim + 1), "action has " + std::to_string(dim + 1) + " entries, expected " + std::to_string(dim));
  Vec nan = Vec::Zero(dim);
  nan[dim - 1] = std::nan("");
  expect_error(*env, nan, "action[" + std::to_string(dim - 1) + "] is NaN");
  Vec inf = Vec::Zero(dim);
  inf[0] = -INFINITY;
  expect_error(*env, inf, "action[0] is -inf");
  if (env->action_space().is_discrete()) {
    expect_error(*env, Vec::Constant(1, env->action_space().n), "out of range");
    expect_error(*env, Vec::Constant(1, 0.5), "not an integer");
  }
  EXPECT_EQ(env->episode_step(), 3);  // rejected actions do not advance the episode
}

TEST_P(SmallEnv, UnknownOptionIsAnErrorNamingIt) {
  try {
    make_env(GetParam(), EnvOptions({{"reset_noise_scal", 0.0}}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reset_noise_scal"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(GetParam()), std::string::npos);
  }
}

TEST_P(SmallEnv, ZeroNoiseStartIsTheSameForEverySeed) {
  auto env = make_env(GetParam(), EnvOptions({{"reset_noise_scale", 0.0}}));
  const Vec a = env->reset(1);
  EXPECT_EQ(env->reset(2), a);
  EXPECT_EQ(env->reset(123456789), a);
}

TEST_P(SmallEnv, TimeLimitTruncatesAndStepsPastTheEndAreErrors) {
  auto env = make_env(GetParam(), EnvOptions({{"max_episode_steps", 3}}));
  env->reset(0);
  // Zero/no-op actions: none of the envs can end its episode in 3 steps from its start that way,
  // except by the clock.
  const Vec noop = Vec::Zero(env->action_space().flat_dim());
  EXPECT_FALSE(env->step(noop).truncated);
  EXPECT_FALSE(env->step(noop).truncated);
  const auto r = env->step(noop);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_THROW(env->step(noop), Error);
}

TEST_P(SmallEnv, RendersAnImageOfTheRequestedSize) {
  auto env = make_env(GetParam());
  env->reset(0);
  const Image img = env->render(120, 80);
  EXPECT_EQ(img.width, 120);
  EXPECT_EQ(img.height, 80);
  int distinct = 0;
  for (size_t i = 3; i < img.rgb.size(); i += 3) distinct += img.rgb[i] != img.rgb[0] || img.rgb[i + 1] != img.rgb[1];
  EXPECT_GT(distinct, 20);  // something is drawn on the background
}

INSTANTIATE_TEST_SUITE_P(All, SmallEnv, ::testing::ValuesIn(kSmallEnvs),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(SmallEnvs, EveryRegisteredSmallEnvIsCovered) {
  for (const auto& e : env_registry().entries())
    if (e.family != "mujoco") {
      EXPECT_NE(std::find(kSmallEnvs.begin(), kSmallEnvs.end(), e.name), kSmallEnvs.end()) << e.name;
    }
}

}  // namespace
}  // namespace rlrepro
