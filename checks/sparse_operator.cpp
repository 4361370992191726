// Check 2: sparsemax / spmax and the sparse Tsallis Bellman operator. Expected values: the simplex
// constraints, a brute-force maximum over a simplex grid, an independent pairwise coordinate-ascent
// search (no sorting, no threshold), and the regularised-MDP gap bound (Tsallis term in [0, (|A|-1)/(2|A|)]).
#include <cmath>
#include <vector>

#include "checks/checks.hpp"
#include "checks/common.hpp"
#include "tabular/generators.hpp"
#include "tabular/operators.hpp"
#include "tabular/sparsemax.hpp"

namespace rlrepro::checks {

using namespace tabular;

namespace {

double tsallis_objective(const std::vector<double>& p, const std::vector<double>& z) {
  double v = 0.5, sq = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    v += p[i] * z[i];
    sq += p[i] * p[i];
  }
  return v - 0.5 * sq;
}

// Maximise <p,z> + (1-||p||^2)/2 over the simplex by moving mass between pairs of coordinates: the
// best transfer t from j to i solves a 1-D concave quadratic exactly, t = ((z_i - z_j) - (p_i - p_j))/2
// clipped to [-p_i, p_j]. For a concave objective on the simplex, no improving pair means the KKT
// conditions hold, so this converges to the global maximum.
double pairwise_search(const std::vector<double>& z) {
  const size_t n = z.size();
  std::vector<double> p(n, 1.0 / double(n));
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double moved = 0.0;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        const double t = std::clamp(((z[i] - z[j]) - (p[i] - p[j])) / 2.0, -p[i], p[j]);
        p[i] += t;
        p[j] -= t;
        moved = std::max(moved, std::abs(t));
      }
    if (moved < 1e-15) break;
  }
  return tsallis_objective(p, z);
}

}  // namespace

CheckResult check_sparse_operator() {
  CheckResult r = begin_check("sparse-operator");
  Rng rng(2);

  // (a) sparsemax is a distribution with exact zeros outside its support.
  double worst_sum = 0.0, min_entry = INFINITY;
  int support_mismatch = 0, vectors = 0;
  for (int n = 2; n <= 8; ++n)
    for (int k = 0; k < 200; ++k, ++vectors) {
      const double scale = std::pow(10.0, rng.uniform(-1, 1.5));
      std::vector<double> z(n), p(n);
      for (auto& x : z) x = scale * rng.normal();
      const auto s = sparsemax(z, p);
      double sum = 0.0;
      int positive = 0;
      for (int i = 0; i < n; ++i) {
        sum += p[i];
        min_entry = std::min(min_entry, p[i]);
        positive += p[i] > 0.0;
        if ((z[i] > s.tau) != (p[i] > 0.0) || (p[i] != 0.0 && !(p[i] > 0.0))) ++support_mismatch;
      }
      if (positive != s.support_size) ++support_mismatch;
      worst_sum = std::max(worst_sum, std::abs(sum - 1.0));
    }
  r.near("max |sum_i sparsemax(z)_i - 1| over random z", 0.0, worst_sum, 1e-12);
  r.at_least("min sparsemax(z)_i (non-negative)", 0.0, min_entry, 0.0);
  r.near("entries that are not exactly 0 off the support (or 0 on it)", 0.0, support_mismatch, 0.0);

  // (b) spmax(z) = max over the simplex, by brute force on a grid (|A| = 3, step h). Flooring two
  // coordinates of the maximiser (the third takes the rest) gives a grid point within L1 distance 4h;
  // the objective's gradient z - p is bounded by max|z| + 1, so the grid maximum is at most
  // 4h (max|z| + 1) below the true maximum.
  constexpr int kGrid = 600;
  const double h = 1.0 / kGrid;
  double grid_lo = INFINITY, grid_hi = -INFINITY, grid_bound = 0.0;
  for (int k = 0; k < 12; ++k) {
    std::vector<double> z(3), p(3);
    for (auto& x : z) x = rng.uniform(-2, 2);
    double best = -INFINITY;
    for (int i = 0; i <= kGrid; ++i)
      for (int j = 0; i + j <= kGrid; ++j) {
        p = {i * h, j * h, (kGrid - i - j) * h};
        best = std::max(best, tsallis_objective(p, z));
      }
    const double zmax = std::max({std::abs(z[0]), std::abs(z[1]), std::abs(z[2])});
    grid_bound = std::max(grid_bound, 4 * h * (zmax + 1.0));
    const double diff = spmax(z) - best;  // >= 0 (spmax is the max), <= the grid bound
    grid_lo = std::min(grid_lo, diff);
    grid_hi = std::max(grid_hi, diff);
  }
  r.at_least("min spmax(z) - grid max (nothing on the grid beats spmax)", 0.0, grid_lo, 1e-12);
  r.at_most("max spmax(z) - grid max (within the grid resolution bound)", grid_bound, grid_hi, 0.0);

  // (c) against the pairwise coordinate-ascent search, |A| = 2..8.
  double search_diff = 0.0;
  for (int n = 2; n <= 8; ++n)
    for (int k = 0; k < 20; ++k) {
      std::vector<double> z(n);
      for (auto& x : z) x = rng.uniform(-3, 3);
      search_diff = std::max(search_diff, std::abs(spmax(z) - pairwise_search(z)));
    }
  r.near("max |spmax(z) - pairwise-search maximum|, |A| = 2..8", 0.0, search_diff, 1e-9);

  // (d) the gap bound on Garnets, and how often sparse regularises less than soft at equal alpha.
  constexpr double kTol = 1e-10, kAlpha = 0.5;
  constexpr int kGarnets = 20;
  double gap_lo = INFINITY, gap_hi = -INFINITY, bound = 0.0;
  int value_gap_smaller = 0, loss_smaller = 0;
  for (int g = 0; g < kGarnets; ++g) {
    const Mdp mdp = make_garnet(10, 4, 3, 200 + g, 0.9);
    bound = kAlpha * (mdp.actions - 1.0) / (2.0 * mdp.actions) / (1.0 - mdp.gamma);
    const Solution opt = value_iteration(mdp, {Operator::Hard}, kTol);
    const Solution sparse = value_iteration(mdp, {Operator::Sparse, kAlpha}, kTol);
    const Solution soft = value_iteration(mdp, {Operator::Soft, kAlpha}, kTol);
    const Eigen::VectorXd gap = sparse.V - opt.V;
    gap_lo = std::min(gap_lo, min_of(gap));
    gap_hi = std::max(gap_hi, max_of(gap));
    value_gap_smaller += gap.mean() < (soft.V - opt.V).mean();
    loss_smaller += (opt.V - true_return(mdp, sparse.pi)).mean() < (opt.V - true_return(mdp, soft.pi)).mean();
  }
  r.within("min_s V*_sparse - V* (in [0, alpha (|A|-1)/(2|A|)/(1-gamma)])", 0.0, bound, gap_lo, 2 * kTol);
  r.within("max_s V*_sparse - V* (in [0, alpha (|A|-1)/(2|A|)/(1-gamma)])", 0.0, bound, gap_hi, 2 * kTol);
  r.detail = {{"random_z_vectors", vectors},
              {"simplex_grid_step", h},
              {"garnets", kGarnets},
              {"alpha", kAlpha},
              {"fraction_sparse_value_gap_below_soft", double(value_gap_smaller) / kGarnets},
              {"fraction_sparse_return_loss_below_soft", double(loss_smaller) / kGarnets},
              {"note", "fractions are measured, not asserted (the SPAC paper's 'less regularisation effect'); "
                       "gaps are state means of V*_reg - V* and of V* - V^pi_reg (true return)"}};
  return r;
}

}  // namespace rlrepro::checks
