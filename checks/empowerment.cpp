// Check 4: k-step empowerment by Blahut-Arimoto. Expected values: in a deterministic world the
// k-step channel is a function of the action sequence, so its capacity is log2 of the number of
// distinct final states, counted here by enumerating every action sequence on the simulator's own
// move rule (not on the MDP matrices); the open 5-action grid's count is 2k^2 + 2k + 1 (the L1 ball);
// binary symmetric channel 1 - H2(p); binary erasure channel 1 - e.
#include <cmath>
#include <set>

#include "checks/checks.hpp"
#include "checks/common.hpp"
#include "core/error.hpp"
#include "tabular/blahut_arimoto.hpp"
#include "tabular/empowerment.hpp"
#include "tabular/generators.hpp"

namespace rlrepro::checks {

using namespace tabular;

namespace {

constexpr double kTolBits = 1e-9;

// Reachable final cells after every sequence of k moves on a width x height grid (walls block).
int count_reachable(int width, int height, const int* dx, const int* dy, int actions, int x, int y, int k) {
  std::set<std::pair<int, int>> now{{x, y}};
  for (int step = 0; step < k; ++step) {
    std::set<std::pair<int, int>> next;
    for (auto [cx, cy] : now)
      for (int a = 0; a < actions; ++a)
        next.insert({std::clamp(cx + dx[a], 0, width - 1), std::clamp(cy + dy[a], 0, height - 1)});
    now.swap(next);
  }
  return int(now.size());
}

// A one-state source whose actions are the channel's inputs and whose next states are its outputs.
Mdp channel_mdp(const Eigen::MatrixXd& w) {
  Mdp mdp(1 + int(w.cols()), int(w.rows()), 0.9);
  for (int x = 0; x < w.rows(); ++x)
    for (int y = 0; y < w.cols(); ++y) mdp.P(0, x, 1 + y) = w(x, y);
  for (int s = 1; s < mdp.states; ++s)
    for (int a = 0; a < mdp.actions; ++a) mdp.P(s, a, s) = 1.0;
  return mdp;
}

double h2(double p) { return p <= 0.0 || p >= 1.0 ? 0.0 : -p * std::log2(p) - (1 - p) * std::log2(1 - p); }

}  // namespace

CheckResult check_empowerment(const EmpowermentCheckOptions& o) {
  CheckResult r = begin_check("empowerment");
  double worst_gap = 0.0;
  // The capacity lies in [value, value + gap]; gap < kTolBits, plus rounding.
  const double tol = 2 * kTolBits;

  // Deterministic chain (left/stay/right) and bounded grid, every state, k = 1..3.
  {
    constexpr int kChain = 7;
    const int dx[3] = {-1, 0, 1}, dy[3] = {0, 0, 0};
    const Mdp chain = make_chain(kChain);
    double err = 0.0;
    for (int k = 1; k <= 3; ++k) {
      const auto e = empowerment(chain, k, kTolBits);
      worst_gap = std::max(worst_gap, e.max_gap_bits);
      for (int s = 0; s < kChain; ++s)
        err = std::max(err, std::abs(e.bits[s] - std::log2(count_reachable(kChain, 1, dx, dy, 3, s, 0, k))));
    }
    r.near("chain of 7, k = 1..3, all states: max |E_k - log2(#reachable)| (bits)", 0.0, err, tol);
  }
  {
    constexpr int kW = 4, kH = 3;
    const int dx[5] = {0, 0, 0, -1, 1}, dy[5] = {0, -1, 1, 0, 0};
    const Mdp grid = make_grid(kW, kH, 0.0);
    double err = 0.0;
    for (int k = 1; k <= 3; ++k) {
      const auto e = empowerment(grid, k, kTolBits);
      worst_gap = std::max(worst_gap, e.max_gap_bits);
      for (int s = 0; s < kW * kH; ++s)
        err = std::max(err, std::abs(e.bits[s] - std::log2(count_reachable(kW, kH, dx, dy, 5, s % kW, s / kW, k))));
    }
    r.near("4x3 walled grid, 5 actions, k = 1..3, all states: max |E_k - log2(#reachable)| (bits)", 0.0, err, tol);
  }
  // Open grid: the centre of a 9x9 grid never meets a wall within k <= 4 steps.
  {
    const Mdp grid = make_grid(9, 9, 0.0);
    const int centre = 4 * 9 + 4;
    nlohmann::json per_k = nlohmann::json::array();
    double err = 0.0;
    for (int k = 1; k <= 4; ++k) {
      const Eigen::MatrixXd w = k_step_channel(grid, centre, k);
      const auto c = channel_capacity_bits(w, kTolBits);
      worst_gap = std::max(worst_gap, c.gap_bits);
      const double expected = std::log2(2.0 * k * k + 2.0 * k + 1.0);
      err = std::max(err, std::abs(c.bits - expected));
      per_k.push_back({{"k", k}, {"expected_bits", expected}, {"measured_bits", c.bits}, {"iterations", c.iterations}});
    }
    r.near("open grid centre, k = 1..4: max |E_k - log2(2k^2 + 2k + 1)| (bits)", 0.0, err, tol);
    r.detail["open_grid"] = per_k;
  }
  // Noisy channels, through the MDP's 1-step empowerment of the source state.
  {
    const double p = o.bsc_flip;
    Eigen::MatrixXd bsc(2, 2);
    bsc << 1 - p, p, p, 1 - p;
    const auto e = empowerment(channel_mdp(bsc), 1, kTolBits);
    worst_gap = std::max(worst_gap, e.max_gap_bits);
    r.near(cat("binary symmetric channel p = ", num(p), ": E_1 = 1 - H2(p) (bits)"), 1.0 - h2(o.bsc_flip_assumed), e.bits[0], tol);
  }
  {
    constexpr double kErase = 0.3;
    Eigen::MatrixXd bec(2, 3);
    bec << 1 - kErase, kErase, 0, 0, kErase, 1 - kErase;
    const auto e = empowerment(channel_mdp(bec), 1, kTolBits);
    worst_gap = std::max(worst_gap, e.max_gap_bits);
    r.near("binary erasure channel e = 0.3: E_1 = 1 - e (bits)", 1.0 - kErase, e.bits[0], tol);
  }
  r.at_most("largest Blahut-Arimoto bound gap (bits) below its tolerance", kTolBits, worst_gap, 0.0);
  return r;
}

}  // namespace rlrepro::checks
