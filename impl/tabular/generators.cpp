#include "tabular/generators.hpp"

#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro::tabular {

Mdp make_chain(int n, double gamma) {
  if (n < 1) fail("chain: number of states must be at least 1, got ", n);
  Mdp mdp(n, 3, gamma);
  for (int s = 0; s < n; ++s)
    for (int a = 0; a < 3; ++a) {
      const int next = std::clamp(s + a - 1, 0, n - 1);
      mdp.P(s, a, next) = 1.0;
      mdp.R(s, a) = next == n - 1 ? 1.0 : 0.0;
    }
  validate(mdp);
  return mdp;
}

Mdp make_grid(int width, int height, double slip, double gamma, bool torus) {
  if (width < 1 || height < 1) fail("grid: width and height must be at least 1, got ", width, " x ", height);
  if (!(slip >= 0.0 && slip <= 1.0)) fail("grid: slip must lie in [0, 1], got ", slip);
  constexpr int kActions = 5;
  constexpr int dx[kActions] = {0, 0, 0, -1, 1}, dy[kActions] = {0, -1, 1, 0, 0};
  Mdp mdp(width * height, kActions, gamma);
  const int goal = width * height - 1;
  auto move = [&](int x, int y, int a) {
    int nx = x + dx[a], ny = y + dy[a];
    if (torus) {
      nx = (nx + width) % width;
      ny = (ny + height) % height;
    } else {
      nx = std::clamp(nx, 0, width - 1);
      ny = std::clamp(ny, 0, height - 1);
    }
    return ny * width + nx;
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int s = y * width + x;
      for (int a = 0; a < kActions; ++a) {
        mdp.P(s, a, move(x, y, a)) += 1.0 - slip;
        for (int b = 0; b < kActions; ++b) mdp.P(s, a, move(x, y, b)) += slip / kActions;
        mdp.R(s, a) = mdp.P(s, a, goal);
      }
    }
  validate(mdp);
  return mdp;
}

Mdp make_garnet(int states, int actions, int branching, uint64_t seed, double gamma) {
  if (branching < 1 || branching > states)
    fail("garnet: branching must lie in [1, states = ", states, "], got ", branching);
  Mdp mdp(states, actions, gamma);
  Rng rng(seed);
  std::vector<int> order(states);
  std::vector<double> cuts(branching + 1);
  for (int s = 0; s < states; ++s)
    for (int a = 0; a < actions; ++a) {
      std::iota(order.begin(), order.end(), 0);
      for (int i = 0; i < branching; ++i)  // partial Fisher-Yates: the first b entries are a uniform subset
        std::swap(order[i], order[i + rng.uniform_int(uint64_t(states - i))]);
      cuts[0] = 0.0;
      cuts[branching] = 1.0;
      for (int i = 1; i < branching; ++i) cuts[i] = rng.uniform();
      std::sort(cuts.begin() + 1, cuts.end() - 1);
      for (int i = 0; i < branching; ++i) mdp.P(s, a, order[i]) = cuts[i + 1] - cuts[i];
      mdp.R(s, a) = rng.uniform();
    }
  validate(mdp);
  return mdp;
}

}  // namespace rlrepro::tabular
