#pragma once
// MinAtar-style Pong (designed here; MinAtar has no Pong). Kept from Atari Pong: two paddles on
// opposite sides, the agent on the right, a ball that bounces off the top and bottom walls, +1
// when the opponent misses, -1 when the agent misses, the game ends when one side reaches
// points_to_win (Atari: 21; default here 11 to keep episodes short), so scores are graded in
// [-points_to_win, points_to_win]; where the ball meets the paddle decides its vertical direction
// (the agent can aim).
// Simplified: 10x10 grid; paddles 2 cells tall in columns 0 (opponent) and 9 (agent), moving one
// cell per step; the ball moves diagonally one cell per step (as in MinAtar Breakout); walls and
// paddles reflect it the way MinAtar Breakout's walls and paddle do (it keeps its column for that
// step); hitting the paddle's upper cell sends it up, the lower cell down. The opponent is
// scripted: each step, with probability opponent_skill (0.8), it moves one cell toward covering
// the row the ball enters next, otherwise it stands still; the ball moves as fast as a paddle, so
// a lagging opponent cannot catch up and aimed returns win points. Measured with uniform-random
// agent actions (100 games, first to 11): mean return -5.5 at skill 0.8, -9.7 at skill 1. After a point the ball is served from the centre
// columns, at a random row in 2..7, in a random diagonal direction.
// Channels: paddle (agent), opponent, ball, trail. Minimal actions n, u, d. Order within a step:
// agent paddle, opponent paddle, ball. reset_noise_scale = 0 makes the first serve deterministic
// (row 4, towards the agent, downwards). max_episode_steps default 5000. StepInfo: score, opponent_score.
#include "envs/minatar/minatar_env.hpp"

namespace rlrepro {

class PongEnv final : public MinAtarEnv {
 public:
  explicit PongEnv(const EnvOptions& opts = {});

  struct Game {
    int paddle = 4, opponent = 4;  // top cell of each 2-cell paddle, in [0, 8]
    int ball_x = 4, ball_y = 4, dx = 1, dy = 1, last_x = 4, last_y = 4;
    int score = 0, opponent_score = 0;
  };
  Game& game() { return g_; }
  const Game& game() const { return g_; }

 private:
  void game_reset() override;
  double game_act(int action) override;
  void draw(Vec& obs) const override;
  void save_game(StateWriter& w) const override { w.put(g_); }
  void load_game(StateReader& r) override { g_ = r.get<Game>(); }
  void update_info(StepInfo& info) const override {
    info = {{"score", double(g_.score)}, {"opponent_score", double(g_.opponent_score)}};
  }
  void serve(bool deterministic);

  int points_to_win_;
  double opponent_skill_;
  Game g_;
};

}  // namespace rlrepro
