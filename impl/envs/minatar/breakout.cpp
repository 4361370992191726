#include "envs/minatar/breakout.hpp"

#include <algorithm>

namespace rlrepro {

namespace {
enum { kPaddle = 0, kBall = 1, kTrail = 2, kBrick = 3 };
// MinAtar's direction remaps: off a side wall, off the top/a brick/the paddle's centre, off the
// paddle's edge.
constexpr int kFlipX[4] = {1, 0, 3, 2}, kFlipY[4] = {3, 2, 1, 0}, kFlipBoth[4] = {2, 3, 0, 1};
}  // namespace

BreakoutEnv::BreakoutEnv(const EnvOptions& opts)
    : MinAtarEnv("MinAtar-Breakout-v0",
                 {{"paddle", {80, 160, 255}}, {"ball", {255, 255, 255}}, {"trail", {110, 110, 110}},
                  {"brick", {230, 90, 40}}},
                 {kNoop, kLeft, kRight}, opts, 10000),
      start_lives_(static_cast<int>(opts.get("lives", 1))) {
  if (start_lives_ < 1) fail(name(), ": option lives must be at least 1");
  finish_construction(opts);
}

void BreakoutEnv::serve() {
  g_.ball_y = 3;
  const int start = reset_noise_scale_ == 0 ? 0 : static_cast<int>(rng_.uniform_int(2));
  g_.ball_x = start == 0 ? 0 : 9;
  g_.ball_dir = start == 0 ? 2 : 3;
  g_.strike = false;
  g_.last_x = g_.ball_x;
  g_.last_y = g_.ball_y;
}

void BreakoutEnv::game_reset() {
  g_ = Game{};
  g_.pos = 4;
  for (int y = 1; y <= 3; ++y) g_.brick[y].fill(1);
  g_.lives = start_lives_;
  serve();
}

double BreakoutEnv::game_act(int a) {
  double r = 0;
  if (a == kLeft) g_.pos = std::max(0, g_.pos - 1);
  else if (a == kRight) g_.pos = std::min(9, g_.pos + 1);

  g_.last_x = g_.ball_x;
  g_.last_y = g_.ball_y;
  static constexpr int dx[4] = {-1, 1, 1, -1}, dy[4] = {-1, -1, 1, 1};
  int new_x = g_.ball_x + dx[g_.ball_dir], new_y = g_.ball_y + dy[g_.ball_dir];

  bool strike_toggle = false, missed = false;
  if (new_x < 0 || new_x > 9) {
    new_x = std::clamp(new_x, 0, 9);
    g_.ball_dir = kFlipX[g_.ball_dir];
  }
  if (new_y < 0) {
    new_y = 0;
    g_.ball_dir = kFlipY[g_.ball_dir];
  } else if (g_.brick[new_y][new_x] == 1) {
    strike_toggle = true;
    if (!g_.strike) {
      r += 1;
      g_.strike = true;
      g_.brick[new_y][new_x] = 0;
      new_y = g_.last_y;
      g_.ball_dir = kFlipY[g_.ball_dir];
    }
  } else if (new_y == 9) {
    bool any = false;
    for (const auto& row : g_.brick)
      for (uint8_t b : row) any = any || b;
    if (!any)
      for (int y = 1; y <= 3; ++y) g_.brick[y].fill(1);
    if (g_.ball_x == g_.pos) {
      g_.ball_dir = kFlipY[g_.ball_dir];
      new_y = g_.last_y;
    } else if (new_x == g_.pos) {
      g_.ball_dir = kFlipBoth[g_.ball_dir];
      new_y = g_.last_y;
    } else {
      missed = true;
      --g_.lives;
      if (g_.lives <= 0) game_over_ = true;
    }
  }
  if (!strike_toggle) g_.strike = false;
  g_.ball_x = new_x;
  g_.ball_y = new_y;
  // A lost life that is not the last: the ball is served again (the trail starts afresh).
  if (missed && !game_over_) serve();
  return r;
}

void BreakoutEnv::draw(Vec& obs) const {
  set(obs, kBall, g_.ball_y, g_.ball_x);
  set(obs, kPaddle, 9, g_.pos);
  set(obs, kTrail, g_.last_y, g_.last_x);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (g_.brick[y][x]) set(obs, kBrick, y, x);
}

}  // namespace rlrepro
