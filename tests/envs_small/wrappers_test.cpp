#include <gtest/gtest.h>

#include "core/error.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/pong.hpp"
#include "envs/registry.hpp"
#include "envs/wrappers/atari_preprocessing.hpp"
#include "envs/wrappers/clip_reward.hpp"
#include "envs/wrappers/episodic_life.hpp"
#include "envs/wrappers/frame_stack.hpp"
#include "envs/wrappers/noop_reset.hpp"
#include "envs/wrappers/sticky_actions.hpp"

namespace rlrepro {
namespace {

Vec act(double a) { return Vec::Constant(1, a); }

TEST(FrameStack, OldestFirstAndResetFills) {
  FrameStack env(std::make_unique<PendulumEnv>(), 4);
  PendulumEnv ref;
  EXPECT_EQ(env.observation_space().shape, std::vector<int>{12});
  const Vec o0 = ref.reset(7);
  const Vec s0 = env.reset(7);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s0.segment(3 * i, 3), o0);
  const Vec o1 = ref.step(act(1.0)).obs;
  const Vec o2 = ref.step(act(-1.0)).obs;
  env.step(act(1.0));
  const Vec s2 = env.step(act(-1.0)).obs;
  EXPECT_EQ(s2.segment(0, 3), o0);
  EXPECT_EQ(s2.segment(3, 3), o0);
  EXPECT_EQ(s2.segment(6, 3), o1);
  EXPECT_EQ(s2.segment(9, 3), o2);  // newest last
  const Vec o3 = ref.step(act(0.5)).obs, o4 = ref.step(act(0.5)).obs;
  env.step(act(0.5));
  const Vec s4 = env.step(act(0.5)).obs;
  EXPECT_EQ(s4, (Vec(12) << o1, o2, o3, o4).finished());
}

TEST(FrameStack, ImageFramesStackAlongChannels) {
  FrameStack env(std::make_unique<BreakoutEnv>(), 4);
  EXPECT_EQ(env.observation_space().shape, (std::vector<int>{16, 10, 10}));
  EXPECT_EQ(env.observation_space().flat_dim(), 1600);
}

TEST(ClipReward, SignOfReward) {
  ClipReward env(std::make_unique<PendulumEnv>(EnvOptions({{"reset_noise_scale", 0.0}})));
  env.reset(0);
  const auto r0 = env.step(act(0.0));  // upright, at rest, no torque: reward exactly 0
  EXPECT_EQ(r0.reward, 0.0);
  const auto r1 = env.step(act(2.0));  // torque cost 0.004 > 0
  EXPECT_EQ(r1.reward, -1.0);
  EXPECT_EQ(r1.info.back().first, "unclipped_reward");
  EXPECT_NEAR(r1.info.back().second, -0.004, 1e-15);
  ClipReward mg(make_env("MultiGoal-v0"));
  mg.reset(0);
  EXPECT_EQ(mg.step((Vec(2) << 1.0, 0.0).finished()).reward, -1.0);
}

TEST(ClipReward, LargePositiveBecomesOne) {
  ClipReward env(std::make_unique<CartPoleEnv>());
  env.reset(0);
  EXPECT_EQ(env.step(act(1)).reward, 1.0);
}

EnvOptions breakout_two_lives() {
  return EnvOptions({{"sticky_action_prob", 0.0}, {"reset_noise_scale", 0.0}, {"lives", 2}});
}

TEST(EpisodicLife, LifeLossEndsTheEpisodeAndResetContinues) {
  EpisodicLife env(std::make_unique<BreakoutEnv>(breakout_two_lives()));
  env.reset(0);
  // With no-ops the first ball is missed on step 6 (see minatar_test).
  for (int t = 1; t <= 5; ++t) EXPECT_FALSE(env.step(act(0)).terminated);
  const auto lost = env.step(act(0));
  EXPECT_TRUE(lost.terminated);
  EXPECT_EQ(lost.info.back(), (std::pair<std::string, double>("life_lost", 1.0)));
  const Vec kept = lost.obs;
  EXPECT_FALSE(env.game_over());
  const Vec& cont = env.reset();
  EXPECT_EQ(cont, kept);               // same game: nothing was reset
  EXPECT_EQ(env.episode_step(), 6);
  for (int t = 1; t <= 5; ++t) EXPECT_FALSE(env.step(act(0)).terminated);
  const auto over = env.step(act(0));
  EXPECT_TRUE(over.terminated);
  EXPECT_TRUE(env.game_over());
  env.reset();
  EXPECT_EQ(env.episode_step(), 0);  // the game really ended, so the inner env was reset
}

TEST(EpisodicLife, EnvWithoutLivesIsAnError) {
  EpisodicLife env(std::make_unique<PendulumEnv>());
  env.reset(0);
  try {
    env.step(act(0.0));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Pendulum-v1"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("lives"), std::string::npos);
  }
}

TEST(NoopReset, TakesOneToThirtyNoops) {
  auto* inner = new PendulumEnv();
  NoopReset env{std::unique_ptr<Env>(inner), 30};
  env.reset(11);
  int lo = 100, hi = 0;
  for (int i = 0; i < 600; ++i) {
    env.reset();
    EXPECT_EQ(inner->episode_step(), env.last_noop_count());
    lo = std::min(lo, env.last_noop_count());
    hi = std::max(hi, env.last_noop_count());
  }
  // Uniform on 1..30: 600 draws miss an end value with probability (29/30)^600 ~ 1.5e-9.
  EXPECT_EQ(lo, 1);
  EXPECT_EQ(hi, 30);
}

TEST(NoopReset, NoopsAreZeroActionsAndDeterministicPerSeed) {
  NoopReset a(std::make_unique<PendulumEnv>(), 30), b(std::make_unique<PendulumEnv>(), 30);
  const Vec oa = a.reset(5);
  const Vec ob = b.reset(5);
  EXPECT_EQ(oa, ob);
  PendulumEnv ref;
  ref.reset(5);
  Vec o = ref.reset(5);
  for (int i = 0; i < a.last_noop_count(); ++i) o = ref.step(act(0.0)).obs;
  EXPECT_EQ(o, oa);
}

TEST(StickyActions, AlwaysStickyRepeatsTheFirstAction) {
  StickyActions env(std::make_unique<CartPoleEnv>(), 1.0);
  CartPoleEnv ref;
  env.reset(2);
  ref.reset(2);
  const Vec a = env.step(act(1)).obs;
  const Vec b = ref.step(act(1)).obs;
  EXPECT_EQ(a, b);
  for (int t = 0; t < 5; ++t) {
    const auto r = env.step(act(0));  // ignored: the previous action (1) sticks
    const auto q = ref.step(act(1));
    EXPECT_EQ(r.obs, q.obs);
    if (q.terminated) break;
  }
  EXPECT_THROW(env.step(act(5)), Error);  // still validated
}

TEST(StickyActions, NeverStickyIsTransparent) {
  StickyActions env(std::make_unique<CartPoleEnv>(), 0.0);
  CartPoleEnv ref;
  env.reset(2);
  ref.reset(2);
  for (int t = 0; t < 8; ++t) EXPECT_EQ(env.step(act(t % 2)).obs, ref.step(act(t % 2)).obs);
}

TEST(AtariPreprocessing, FullStackContinuesBitIdenticallyAfterLoad) {
  auto make = [] {
    return wrap_atari_preprocessing(std::make_unique<BreakoutEnv>(EnvOptions({{"lives", 3}})));
  };
  auto a = make();
  EXPECT_EQ(a->observation_space().shape, (std::vector<int>{16, 10, 10}));
  a->reset(9);
  Rng rng(1);
  for (int t = 0; t < 40; ++t) {
    const auto r = a->step(act(double(rng.uniform_int(3))));
    if (r.terminated || r.truncated) a->reset();
  }
  const std::string saved = a->save_state();
  std::vector<Vec> obs_a;
  std::vector<double> rew_a;
  Rng rng_b = rng;
  for (int t = 0; t < 60; ++t) {
    const auto r = a->step(act(double(rng.uniform_int(3))));
    obs_a.push_back(r.obs);
    rew_a.push_back(r.reward);
    if (r.terminated || r.truncated) a->reset();
  }
  auto b = make();
  b->load_state(saved);
  for (int t = 0; t < 60; ++t) {
    const auto r = b->step(act(double(rng_b.uniform_int(3))));
    EXPECT_EQ(r.obs, obs_a[t]) << t;
    EXPECT_EQ(r.reward, rew_a[t]) << t;
    if (r.terminated || r.truncated) b->reset();
  }
}

TEST(AtariPreprocessing, EnvWithoutLivesGetsNoEpisodicLife) {
  auto env = wrap_atari_preprocessing(std::make_unique<PongEnv>());
  env->reset(0);
  EXPECT_NO_THROW(env->step(act(0)));
}

}  // namespace
}  // namespace rlrepro
