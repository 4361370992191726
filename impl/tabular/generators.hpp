#pragma once
// Standard test MDPs: a deterministic chain, a gridworld with optional slip, random Garnets.
#include <cstdint>

#include "tabular/mdp.hpp"

namespace rlrepro::tabular {

// States 0..n-1 on a line; actions 0 = left, 1 = stay, 2 = right (blocked at the ends).
// Reward 1 for any action that lands in the right-most state, 0 otherwise.
Mdp make_chain(int n, double gamma = 0.9);

// A width x height grid, state = y * width + x. Actions 0 = stay, 1 = up (y-1), 2 = down (y+1),
// 3 = left, 4 = right; a move into the wall stays put. With probability `slip` the intended action
// is replaced by one drawn uniformly from all five. Reward R(s,a) = probability of landing in the
// goal cell (width-1, height-1). With torus = true the edges wrap around instead of blocking.
Mdp make_grid(int width, int height, double slip = 0.0, double gamma = 0.9, bool torus = false);

// Garnet(S, A, b): every (s, a) leads to b distinct next states drawn uniformly, with probabilities
// given by the gaps of b-1 sorted uniforms; rewards uniform in [0, 1). Deterministic per seed.
Mdp make_garnet(int states, int actions, int branching, uint64_t seed, double gamma = 0.9);

}  // namespace rlrepro::tabular
