#pragma once
// MinAtar Breakout, following kenjyoung/MinAtar minatar/environments/breakout.py rule for rule:
// channels paddle, ball, trail, brick; the paddle (row 9) moves one cell per l/r step; the ball
// moves diagonally one cell per step (directions 0 up-left, 1 up-right, 2 down-right,
// 3 down-left), reflects off the side walls and the top, and off a brick (which it removes, +1;
// a brick hit on two consecutive steps counts only the first, MinAtar's `strike` flag); at
// row 9 it bounces off the paddle (straight back when the paddle is under its current column,
// sideways when under the column it moves to), or the game ends. When no brick is left, three
// new rows (1-3) appear as the ball reaches row 9. Start: ball at row 3, column 0 moving
// down-right or column 9 moving down-left (one fair draw; reset_noise_scale = 0 always takes the
// first), paddle at column 4. MinAtar's Breakout has no difficulty ramp (its difficulty_ramp()
// returns None), so there is nothing to ramp; the refill of bricks is its only escalation.
// Minimal actions n, l, r. Option lives (default 1 = MinAtar): with more, a missed ball costs a
// life and is served again as at the start (bricks and paddle stay), Atari-style, so that the
// end-of-episode-on-life-loss wrapper has something to act on; StepInfo "lives" holds the lives
// left. max_episode_steps default 10000.
#include "envs/minatar/minatar_env.hpp"

namespace rlrepro {

class BreakoutEnv final : public MinAtarEnv {
 public:
  explicit BreakoutEnv(const EnvOptions& opts = {});

  struct Game {
    int ball_x = 0, ball_y = 3, ball_dir = 2, pos = 4, last_x = 0, last_y = 3;
    std::array<std::array<uint8_t, kSize>, kSize> brick{};  // [y][x]
    bool strike = false;
    int lives = 1;
  };
  Game& game() { return g_; }
  const Game& game() const { return g_; }

 private:
  void game_reset() override;
  double game_act(int action) override;
  void draw(Vec& obs) const override;
  void save_game(StateWriter& w) const override { w.put(g_); }
  void load_game(StateReader& r) override { g_ = r.get<Game>(); }
  void update_info(StepInfo& info) const override { info = {{"lives", double(g_.lives)}}; }
  void serve();

  int start_lives_;
  Game g_;
};

}  // namespace rlrepro
