#include "envs/minatar/boxing.hpp"

#include <algorithm>
#include <cstdlib>

namespace rlrepro {

namespace {
enum { kMeCh = 0, kOpCh = 1, kMyFistCh = 2, kOpFistCh = 3 };
}

BoxingEnv::BoxingEnv(const EnvOptions& opts)
    : MinAtarEnv("MinAtar-Boxing-v0",
                 {{"agent", {240, 240, 240}}, {"opponent", {60, 60, 60}}, {"agent_fist", {80, 160, 255}},
                  {"opponent_fist", {230, 60, 60}}},
                 {kNoop, kLeft, kUp, kRight, kDown, kFire}, opts,
                 200),
      ko_points_(static_cast<int>(opts.get("ko_points", 100))),
      opponent_skill_(opts.get("opponent_skill", 0.5)) {
  if (ko_points_ < 1) fail(name(), ": option ko_points must be at least 1");
  if (!(opponent_skill_ >= 0 && opponent_skill_ <= 1)) fail(name(), ": option opponent_skill must lie in [0, 1]");
  finish_construction(opts);
}

int BoxingEnv::facing(const Boxer& a, const Boxer& b) {
  if (b.x != a.x) return b.x > a.x ? 1 : -1;
  return a.x < kSize / 2 ? 1 : -1;
}

bool BoxingEnv::resolve(int action, Boxer& self, Boxer& other) {
  self.punched = false;
  int nx = self.x, ny = self.y;
  switch (action) {
    case kLeft: nx -= 1; break;
    case kRight: nx += 1; break;
    case kUp: ny -= 1; break;
    case kDown: ny += 1; break;
    case kFire: {
      self.punched = true;
      const int f = facing(self, other);
      self.fist_dir = f;
      if (other.y == self.y && other.x == self.x + f) {
        const int bx = other.x + f;
        if (bx >= 0 && bx < kSize) other.x = bx;  // knocked back unless against the ropes
        return true;
      }
      return false;
    }
    default: return false;
  }
  if (nx >= 0 && nx < kSize && ny >= 0 && ny < kSize && !(nx == other.x && ny == other.y)) {
    self.x = nx;
    self.y = ny;
  }
  return false;
}

int BoxingEnv::opponent_action() {
  // Both draws happen every step so that the generator advances the same way whatever is chosen.
  const bool greedy = rng_.uniform() < opponent_skill_;
  const int random_action = static_cast<int>(rng_.uniform_int(6));
  if (!greedy) return random_action;
  const Boxer& op = g_.op;
  const Boxer& me = g_.me;
  if (me.y == op.y && me.x == op.x + facing(op, me)) return kFire;
  if (me.y != op.y) return me.y < op.y ? kUp : kDown;
  return me.x < op.x ? kLeft : kRight;
}

void BoxingEnv::game_reset() {
  g_ = Game{};
  if (reset_noise_scale_ != 0) {
    g_.me.y = static_cast<int>(rng_.uniform_int(kSize));
    g_.op.y = static_cast<int>(rng_.uniform_int(kSize));
  }
}

double BoxingEnv::game_act(int a) {
  double r = 0;
  if (resolve(a, g_.me, g_.op)) {
    r += 1;
    ++g_.score;
  }
  if (g_.score < ko_points_ && resolve(opponent_action(), g_.op, g_.me)) {
    r -= 1;
    ++g_.opponent_score;
  } else if (g_.score >= ko_points_) {
    g_.op.punched = false;
  }
  if (g_.score >= ko_points_ || g_.opponent_score >= ko_points_) game_over_ = true;
  return r;
}

void BoxingEnv::draw(Vec& obs) const {
  set(obs, kMeCh, g_.me.y, g_.me.x);
  set(obs, kOpCh, g_.op.y, g_.op.x);
  auto fist = [&](const Boxer& b, const Boxer& other, int ch) {
    if (!b.punched) return;
    (void)other;
    const int fx = b.x + b.fist_dir;
    if (fx >= 0 && fx < kSize) set(obs, ch, b.y, fx);
  };
  fist(g_.me, g_.op, kMyFistCh);
  fist(g_.op, g_.me, kOpFistCh);
}

}  // namespace rlrepro
