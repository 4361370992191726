#include <gtest/gtest.h>

#include "envs/minatar/boxing.hpp"
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/pong.hpp"

namespace rlrepro {
namespace {

Vec act(int a) { return Vec::Constant(1, a); }
// Minimal action indices of Breakout (n, l, r) and Pong (n, u, d).
constexpr int kN = 0, kL = 1, kR = 2, kU = 1, kD = 2;
EnvOptions deterministic() { return EnvOptions({{"sticky_action_prob", 0.0}, {"reset_noise_scale", 0.0}}); }

enum { kPaddle = 0, kBall = 1, kTrail = 2, kBrick = 3 };

TEST(Breakout, StartState) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  EXPECT_EQ(env.observation_space().shape, (std::vector<int>{4, 10, 10}));
  EXPECT_EQ(env.action_space().n, 3);
  EXPECT_TRUE(env.cell(kBall, 3, 0));
  EXPECT_TRUE(env.cell(kTrail, 3, 0));
  EXPECT_TRUE(env.cell(kPaddle, 9, 4));
  int bricks = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) bricks += env.cell(kBrick, y, x) ? (y >= 1 && y <= 3 ? 1 : 100) : 0;
  EXPECT_EQ(bricks, 30);
}

TEST(Breakout, BrickHitScoresRemovesBrickAndReflects) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  auto& g = env.game();
  g.ball_x = 5, g.ball_y = 4, g.ball_dir = 0;  // moving up-left into the brick at (x 4, y 3)
  const auto r = env.step(act(kN));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(env.cell(kBrick, 3, 4));
  EXPECT_EQ(g.ball_x, 4);
  EXPECT_EQ(g.ball_y, 4);   // stays in the row it came from
  EXPECT_EQ(g.ball_dir, 3); // now down-left
  EXPECT_TRUE(env.cell(kTrail, 4, 5));
}

TEST(Breakout, SideWallReflects) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  auto& g = env.game();
  g.ball_x = 0, g.ball_y = 5, g.ball_dir = 3;  // down-left at the left wall
  env.step(act(kN));
  EXPECT_EQ(g.ball_x, 0);
  EXPECT_EQ(g.ball_y, 6);
  EXPECT_EQ(g.ball_dir, 2);
}

TEST(Breakout, PaddleBouncesStraightAndSideways) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  auto& g = env.game();
  g.ball_x = 4, g.ball_y = 8, g.ball_dir = 2;  // paddle (x 4) under the ball
  EXPECT_FALSE(env.step(act(kN)).terminated);
  EXPECT_EQ(g.ball_dir, 1);  // up-right
  EXPECT_EQ(g.ball_x, 5);
  EXPECT_EQ(g.ball_y, 8);
  g.ball_x = 3, g.ball_y = 8, g.ball_dir = 2;  // paddle under the column it moves into
  EXPECT_FALSE(env.step(act(kN)).terminated);
  EXPECT_EQ(g.ball_dir, 0);  // up-left: sent back the way it came
  EXPECT_EQ(g.ball_x, 4);
}

TEST(Breakout, MissedBallEndsTheEpisode) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  // From (0, 3) down-right with the paddle at 4 the ball reaches row 9 at x 6 on step 6.
  for (int t = 1; t <= 5; ++t) EXPECT_FALSE(env.step(act(kN)).terminated) << t;
  const auto r = env.step(act(kN));
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.reward, 0.0);
}

TEST(Breakout, BricksRefillWhenClearedAndBallReachesBottom) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  auto& g = env.game();
  for (auto& row : g.brick) row.fill(0);
  g.ball_x = 4, g.ball_y = 8, g.ball_dir = 2;
  env.step(act(kN));
  for (int y = 1; y <= 3; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_TRUE(env.cell(kBrick, y, x));
}

TEST(Breakout, LivesOptionServesAgain) {
  EnvOptions o = deterministic();
  o.set("lives", 2);
  BreakoutEnv env(o);
  env.reset(0);
  StepInfo last;
  for (int t = 1; t <= 6; ++t) {
    const auto r = env.step(act(kN));
    EXPECT_FALSE(r.terminated);
    last = r.info;
  }
  EXPECT_EQ(last, (StepInfo{{"lives", 1.0}}));
  EXPECT_EQ(env.game().ball_y, 3);  // served again
  for (int t = 1; t <= 5; ++t) env.step(act(kN));
  EXPECT_TRUE(env.step(act(kN)).terminated);
}

TEST(Breakout, StickyActionsRepeatThePreviousAction) {
  EnvOptions always = deterministic();
  always.set("sticky_action_prob", 1.0);
  BreakoutEnv stuck(always);
  stuck.reset(0);
  stuck.step(act(kR));
  EXPECT_EQ(stuck.game().pos, 4);  // the previous action (0, no-op) was repeated
  BreakoutEnv free(deterministic());
  free.reset(0);
  free.step(act(kR));
  EXPECT_EQ(free.game().pos, 5);
  free.step(act(kL));
  EXPECT_EQ(free.game().pos, 4);
}

TEST(Breakout, StickyRateIsAboutTenPercent) {
  BreakoutEnv env(EnvOptions({{"max_episode_steps", 100000}}));
  env.reset(3);
  // Alternate l and r; a step whose effective action differs from the chosen one is a sticky
  // repeat that can be seen. A repeat is visible only when the previous effective action differs
  // from the current choice, i.e. equals the previous choice: q = P(e_{t-1} = c_{t-1}) solves
  // q = 0.9 + 0.1 (1 - q), q = 1 / 1.1, so the visible rate is 0.1 q = 0.1 / 1.1.
  int sticky = 0, n = 0, prev = env.last_action();
  for (int t = 0; t < 20000; ++t) {
    const int choice = t % 2 == 0 ? kL : kR;
    const int chosen_minatar = choice == kL ? MinAtarEnv::kLeft : MinAtarEnv::kRight;
    const auto r = env.step(act(choice));
    if (env.last_action() != chosen_minatar && env.last_action() == prev) ++sticky;
    prev = env.last_action();
    ++n;
    if (r.terminated || r.truncated) env.reset(), prev = env.last_action();
  }
  EXPECT_NEAR(double(sticky) / n, 0.1 / 1.1, 0.006);  // binomial sd 0.002
}

TEST(Breakout, RenderColoursCells) {
  BreakoutEnv env(deterministic());
  env.reset(0);
  const Image img = env.render(100, 100);
  const uint8_t* paddle = img.pixel(4 * 10 + 5, 9 * 10 + 5);
  EXPECT_EQ(paddle[0], env.channels()[kPaddle].rgb[0]);
  EXPECT_EQ(paddle[2], env.channels()[kPaddle].rgb[2]);
  const uint8_t* empty = img.pixel(5 * 10 + 5, 6 * 10 + 5);
  EXPECT_EQ(empty[0] + empty[1] + empty[2], 0);
  const uint8_t* brick = img.pixel(5, 2 * 10 + 5);
  EXPECT_EQ(brick[0], env.channels()[kBrick].rgb[0]);
}

TEST(Pong, OpponentMissScoresForTheAgent) {
  EnvOptions o = deterministic();
  o.set("opponent_skill", 0.0);  // the opponent never moves
  PongEnv env(o);
  env.reset(0);
  auto& g = env.game();
  g.opponent = 0, g.ball_x = 1, g.ball_y = 5, g.dx = -1, g.dy = 1;
  const auto r = env.step(act(kN));
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_EQ(g.score, 1);
  EXPECT_EQ(r.info[0].second, 1.0);
  EXPECT_TRUE(g.ball_x == 4 || g.ball_x == 5);  // served from the centre
}

TEST(Pong, AgentMissAndAimedReturn) {
  EnvOptions o = deterministic();
  o.set("opponent_skill", 0.0);
  PongEnv env(o);
  env.reset(0);
  auto& g = env.game();
  g.paddle = 0, g.ball_x = 8, g.ball_y = 5, g.dx = 1, g.dy = 1;
  EXPECT_EQ(env.step(act(kN)).reward, -1.0);
  EXPECT_EQ(g.opponent_score, 1);
  // Upper paddle cell (row 5) meets the ball entering row 5: back left, upwards, same column.
  g.paddle = 5, g.ball_x = 8, g.ball_y = 4, g.dx = 1, g.dy = 1;
  EXPECT_EQ(env.step(act(kN)).reward, 0.0);
  EXPECT_EQ(g.dx, -1);
  EXPECT_EQ(g.dy, -1);
  EXPECT_EQ(g.ball_x, 8);
  EXPECT_EQ(g.ball_y, 5);
  // Lower cell: downwards.
  g.paddle = 4, g.ball_x = 8, g.ball_y = 4, g.dx = 1, g.dy = 1;
  env.step(act(kN));
  EXPECT_EQ(g.dy, 1);
}

TEST(Pong, PaddleMovesAndWallsReflect) {
  PongEnv env(deterministic());
  env.reset(0);
  auto& g = env.game();
  env.step(act(kU));
  EXPECT_EQ(g.paddle, 3);
  env.step(act(kD));
  EXPECT_EQ(g.paddle, 4);
  g.ball_x = 5, g.ball_y = 0, g.dx = 1, g.dy = -1;
  env.step(act(kN));
  EXPECT_EQ(g.ball_y, 0);
  EXPECT_EQ(g.dy, 1);
  EXPECT_EQ(g.ball_x, 6);
}

TEST(Pong, GameEndsAtPointsToWin) {
  EnvOptions o = deterministic();
  o.set("points_to_win", 1);
  o.set("opponent_skill", 0.0);
  PongEnv env(o);
  env.reset(0);
  auto& g = env.game();
  g.paddle = 0, g.ball_x = 8, g.ball_y = 5, g.dx = 1, g.dy = 1;
  const auto r = env.step(act(kN));
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);
}

TEST(Boxing, LandedPunchScoresAndKnocksBack) {
  EnvOptions o = deterministic();
  o.set("opponent_skill", 1.0);  // greedy opponent
  BoxingEnv env(o);
  env.reset(0);
  auto& g = env.game();
  g.me = {4, 4, false, 1};
  g.op = {5, 4, false, -1};
  const auto r = env.step(act(MinAtarEnv::kFire));
  // Agent's punch lands (+1) and pushes the opponent to x 6; the greedy opponent steps back to 5.
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_EQ(g.score, 1);
  EXPECT_EQ(g.op.x, 5);
  EXPECT_TRUE(env.cell(2, 4, 5));  // agent's fist drawn where it struck
  // Standing still in reach: the opponent punches and knocks the agent back to x 3.
  const auto r2 = env.step(act(MinAtarEnv::kNoop));
  EXPECT_EQ(r2.reward, -1.0);
  EXPECT_EQ(g.me.x, 3);
  EXPECT_TRUE(env.cell(3, 4, 4));
}

TEST(Boxing, RopesStopTheKnockBackAndBlockMoves) {
  EnvOptions o = deterministic();
  o.set("opponent_skill", 1.0);
  BoxingEnv env(o);
  env.reset(0);
  auto& g = env.game();
  g.me = {8, 4, false, 1};
  g.op = {9, 4, false, -1};
  const auto r = env.step(act(MinAtarEnv::kFire));
  // Both punches land: the opponent cannot be pushed past the ropes, the agent is pushed to 7.
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_EQ(g.op.x, 9);
  EXPECT_EQ(g.me.x, 7);
  EXPECT_EQ(g.score, 1);
  EXPECT_EQ(g.opponent_score, 1);
}

TEST(Boxing, KnockOutEndsAndRoundTruncates) {
  EnvOptions o = deterministic();
  o.set("ko_points", 1);
  o.set("opponent_skill", 1.0);
  BoxingEnv env(o);
  env.reset(0);
  env.game().me = {4, 4, false, 1};
  env.game().op = {5, 4, false, -1};
  EXPECT_TRUE(env.step(act(MinAtarEnv::kFire)).terminated);
  BoxingEnv round(EnvOptions({{"max_episode_steps", 5}, {"opponent_skill", 0.0}}));
  round.reset(1);
  for (int t = 1; t <= 5; ++t) {
    const auto r = round.step(act(MinAtarEnv::kNoop));
    EXPECT_EQ(r.truncated, t == 5);
  }
}

}  // namespace
}  // namespace rlrepro
