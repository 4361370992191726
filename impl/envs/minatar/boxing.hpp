#pragma once
// MinAtar-style Boxing (designed here; MinAtar has no Boxing). Kept from Atari Boxing: a top-down
// ring with two boxers, +1 for every punch the agent lands and -1 for every punch it takes, a
// timed round (the episode's time limit, max_episode_steps = 200 by default, reported as truncation
// because the clock is not part of the observation) and a knock-out that ends the game when
// either side has landed ko_points punches (100, as in Atari), so scores are graded; a landed
// punch knocks the other boxer back, and a boxer pinned against the ropes can be hit again and
// again, the same cornering that wins Atari Boxing.
// Simplified: 10x10 grid, each boxer one cell, boxers may not share a cell; moves are one cell
// (l, u, r, d; blocked by the ropes and by the other boxer); punches are horizontal only: f puts
// a fist in the cell beside the boxer on the side facing the other boxer (facing = the sign of
// the horizontal offset; when both share a column, toward the ring's centre), and it lands when
// the other boxer stands in that cell. The knock-back moves the hit boxer one cell away in the
// punch's direction when that cell is inside the ring. No stamina, no arm animation, no
// cool-down. The opponent is scripted: each step, with probability opponent_skill (0.5) it plays
// the greedy boxer (punch when in reach, else step to the agent's row, else step toward it
// until in reach), otherwise a uniformly random one of the six actions.
// Channels: agent, opponent, agent_fist, opponent_fist (fists show only on the step a punch is
// thrown). All six MinAtar actions are used. Order within a step: agent, then opponent.
// Start: agent at (x 2, y 4), opponent at (7, 5); reset_noise_scale > 0 puts each at a uniform
// row instead. StepInfo: score, opponent_score.
#include "envs/minatar/minatar_env.hpp"

namespace rlrepro {

class BoxingEnv final : public MinAtarEnv {
 public:
  explicit BoxingEnv(const EnvOptions& opts = {});

  struct Boxer {
    int x = 0, y = 0;
    bool punched = false;  // threw a punch this step (fist drawn)
    int fist_dir = 1;      // side of that punch
  };
  struct Game {
    Boxer me{2, 4, false, 1}, op{7, 5, false, -1};
    int score = 0, opponent_score = 0;
  };
  Game& game() { return g_; }
  const Game& game() const { return g_; }
  // Which way `a` faces when punching `b`: +1 right, -1 left.
  static int facing(const Boxer& a, const Boxer& b);

 private:
  void game_reset() override;
  double game_act(int action) override;
  void draw(Vec& obs) const override;
  void save_game(StateWriter& w) const override { w.put(g_); }
  void load_game(StateReader& r) override { g_ = r.get<Game>(); }
  void update_info(StepInfo& info) const override {
    info = {{"score", double(g_.score)}, {"opponent_score", double(g_.opponent_score)}};
  }
  // Applies one action of `self` against `other`; returns true when a punch landed.
  static bool resolve(int action, Boxer& self, Boxer& other);
  int opponent_action();

  int ko_points_;
  double opponent_skill_;
  Game g_;
};

}  // namespace rlrepro
