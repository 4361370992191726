#include "envs/minatar/pong.hpp"

#include <algorithm>

namespace rlrepro {

namespace {
enum { kPaddleCh = 0, kOpponentCh = 1, kBallCh = 2, kTrailCh = 3 };
}

PongEnv::PongEnv(const EnvOptions& opts)
    : MinAtarEnv("MinAtar-Pong-v0",
                 {{"paddle", {80, 200, 80}}, {"opponent", {230, 120, 40}}, {"ball", {255, 255, 255}},
                  {"trail", {110, 110, 110}}},
                 {kNoop, kUp, kDown}, opts, 5000),
      points_to_win_(static_cast<int>(opts.get("points_to_win", 11))),
      opponent_skill_(opts.get("opponent_skill", 0.8)) {
  if (points_to_win_ < 1) fail(name(), ": option points_to_win must be at least 1");
  if (!(opponent_skill_ >= 0 && opponent_skill_ <= 1)) fail(name(), ": option opponent_skill must lie in [0, 1]");
  finish_construction(opts);
}

void PongEnv::serve(bool deterministic) {
  if (deterministic) {
    g_.dx = 1;
    g_.dy = 1;
    g_.ball_y = 4;
  } else {
    g_.dx = rng_.bernoulli(0.5) ? 1 : -1;
    g_.dy = rng_.bernoulli(0.5) ? 1 : -1;
    g_.ball_y = 2 + static_cast<int>(rng_.uniform_int(6));
  }
  g_.ball_x = g_.dx > 0 ? 4 : 5;
  g_.last_x = g_.ball_x;
  g_.last_y = g_.ball_y;
}

void PongEnv::game_reset() {
  g_ = Game{};
  serve(reset_noise_scale_ == 0);
}

double PongEnv::game_act(int a) {
  if (a == kUp) g_.paddle = std::max(0, g_.paddle - 1);
  else if (a == kDown) g_.paddle = std::min(8, g_.paddle + 1);

  // One draw every step, moving or not, so the generator advances the same way whatever happens.
  if (rng_.uniform() < opponent_skill_) {
    // Aim at the row the ball enters next (a wall keeps it in the edge row), one cell per step.
    const int target = std::clamp(g_.ball_y + g_.dy, 0, 9);
    if (target < g_.opponent) g_.opponent -= 1;
    else if (target > g_.opponent + 1) g_.opponent += 1;
  }

  g_.last_x = g_.ball_x;
  g_.last_y = g_.ball_y;
  int new_x = g_.ball_x + g_.dx, new_y = g_.ball_y + g_.dy;
  if (new_y < 0 || new_y > 9) {
    new_y = std::clamp(new_y, 0, 9);
    g_.dy = -g_.dy;
  }
  double r = 0;
  bool point = false;
  auto meets = [&](int top, int dx_after) {
    if (new_y == top || new_y == top + 1) {
      g_.dx = dx_after;
      g_.dy = new_y == top ? -1 : 1;
      new_x = g_.ball_x;  // reflected: the ball keeps its column this step
      return true;
    }
    return false;
  };
  if (new_x == 9 && !meets(g_.paddle, -1)) {
    r = -1;
    ++g_.opponent_score;
    point = true;
  } else if (new_x == 0 && !meets(g_.opponent, 1)) {
    r = 1;
    ++g_.score;
    point = true;
  }
  g_.ball_x = new_x;
  g_.ball_y = new_y;
  if (point) {
    if (g_.score >= points_to_win_ || g_.opponent_score >= points_to_win_) game_over_ = true;
    else serve(false);
  }
  return r;
}

void PongEnv::draw(Vec& obs) const {
  for (int k = 0; k < 2; ++k) {
    set(obs, kPaddleCh, g_.paddle + k, 9);
    set(obs, kOpponentCh, g_.opponent + k, 0);
  }
  set(obs, kBallCh, g_.ball_y, g_.ball_x);
  set(obs, kTrailCh, g_.last_y, g_.last_x);
}

}  // namespace rlrepro
