// Check 5: the one-step empowered Bellman operator of the EAC paper (eq. 8). Expected values: the
// contraction modulus gamma; the sandwich alpha V* <= V_beta <= alpha V* + beta ln|A|/(1-gamma)
// (mutual information lies in [0, ln|A|], and the hard-optimal deterministic policy has I = 0);
// closed forms beta C/(1-gamma) on worlds where every state has the same one-step capacity C; and a
// brute-force search over a fine policy grid on a 2-state, 2-action MDP, whose objective is written
// out here from eq. (8) with the posterior q (not through the library's evaluation code).
#include <array>
#include <cmath>

#include "checks/checks.hpp"
#include "checks/common.hpp"
#include "tabular/generators.hpp"
#include "tabular/operators.hpp"

namespace rlrepro::checks {

using namespace tabular;

namespace {

constexpr double kInner = 1e-11;  // Blahut-Arimoto value gap per state
constexpr double kTol = 1e-11;    // value iteration: sup distance to the fixed point

// V^pi of a 2-state, 2-action MDP under eq. (8), for pi(a0|s) = x[s], solved by Cramer's rule.
std::array<double, 2> two_state_value(const Mdp& m, double alpha, double beta, const std::array<double, 2>& x) {
  double r[2], pp[2][2];
  for (int s = 0; s < 2; ++s) {
    const double pi[2] = {x[s], 1.0 - x[s]};
    r[s] = 0.0;
    pp[s][0] = pp[s][1] = 0.0;
    for (int n = 0; n < 2; ++n) {
      const double marginal = pi[0] * m.P(s, 0, n) + pi[1] * m.P(s, 1, n);
      for (int a = 0; a < 2; ++a) {
        if (pi[a] <= 0.0 || m.P(s, a, n) <= 0.0) continue;
        const double posterior = m.P(s, a, n) * pi[a] / marginal;  // q(a | s', s)
        r[s] += pi[a] * m.P(s, a, n) * (alpha * m.R(s, a) + beta * std::log(posterior / pi[a]));
        pp[s][n] += pi[a] * m.P(s, a, n);
      }
    }
  }
  const double g = m.gamma;
  const double a11 = 1 - g * pp[0][0], a12 = -g * pp[0][1], a21 = -g * pp[1][0], a22 = 1 - g * pp[1][1];
  const double det = a11 * a22 - a12 * a21;
  return {(r[0] * a22 - a12 * r[1]) / det, (a11 * r[1] - a21 * r[0]) / det};
}

Mdp ring(int n, double gamma) {
  Mdp m(n, 3, gamma);
  for (int s = 0; s < n; ++s)
    for (int a = 0; a < 3; ++a) m.P(s, a, (s + a - 1 + n) % n) = 1.0;
  return m;
}

}  // namespace

CheckResult check_empowered_operator() {
  CheckResult r = begin_check("empowered-operator");

  // Contraction on a Garnet. Each computed backup is within kInner below the exact one, so the
  // measured ratio may exceed gamma by at most 2 kInner / |V1 - V2|.
  {
    const Mdp mdp = make_garnet(6, 3, 3, 51, 0.9);
    const OperatorParams op{Operator::Empowered, 1.0, 0.5, kInner};
    Rng rng(5);
    double ratio = 0.0, min_dist = INFINITY;
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd v1 = random_vector(rng, mdp.states, -5, 5), v2 = random_vector(rng, mdp.states, -5, 5);
      const double d = sup_distance(v1, v2);
      min_dist = std::min(min_dist, d);
      ratio = std::max(ratio, sup_distance(apply_operator(mdp, v1, op).V, apply_operator(mdp, v2, op).V) / d);
    }
    r.at_most("max over random V pairs of |TV1 - TV2|_inf / |V1 - V2|_inf (<= gamma)", mdp.gamma, ratio, 2 * kInner / min_dist);
  }

  // beta -> 0: the sandwich alpha V* <= V_beta <= alpha V* + beta ln|A|/(1-gamma), alpha = 2.
  {
    const Mdp mdp = make_garnet(8, 3, 3, 52, 0.9);
    constexpr double kAlpha = 2.0;
    const Eigen::VectorXd hard = value_iteration(mdp, {Operator::Hard}, kTol).V;
    nlohmann::json sup_diff = nlohmann::json::array();
    for (double beta : {1e-1, 1e-2, 1e-3}) {
      const Eigen::VectorXd v = value_iteration(mdp, {Operator::Empowered, kAlpha, beta, kInner}, kTol).V;
      const Eigen::VectorXd diff = v - kAlpha * hard;
      const double upper = beta * std::log(double(mdp.actions)) / (1 - mdp.gamma);
      // Both solutions are within kTol (the scaled hard one within alpha kTol) of their fixed points.
      const double tol = (1 + kAlpha) * kTol + kInner / (1 - mdp.gamma);
      r.within(cat("beta = ", num(beta), ": min_s V_beta - alpha V*_hard in [0, beta ln|A|/(1-gamma)]"), 0.0, upper, min_of(diff), tol);
      r.within(cat("beta = ", num(beta), ": max_s V_beta - alpha V*_hard in [0, beta ln|A|/(1-gamma)]"), 0.0, upper, max_of(diff), tol);
      sup_diff.push_back({{"beta", beta}, {"sup_diff", max_of(diff)}, {"bound", upper}});
    }
    r.detail["beta_to_zero"] = sup_diff;
  }

  // alpha = 0: discounted cumulative empowerment, closed forms where every state has capacity C.
  {
    constexpr double kBeta = 0.7, kGamma = 0.8, kFlip = 0.2;
    Mdp bsc(2, 2, kGamma);  // action 0 stays, action 1 switches, each failing with probability kFlip
    for (int s = 0; s < 2; ++s) {
      bsc.P(s, 0, s) = 1 - kFlip;
      bsc.P(s, 0, 1 - s) = kFlip;
      bsc.P(s, 1, 1 - s) = 1 - kFlip;
      bsc.P(s, 1, s) = kFlip;
    }
    const double h_nats = -kFlip * std::log(kFlip) - (1 - kFlip) * std::log(1 - kFlip);
    struct Case { const char* what; Mdp mdp; double capacity_nats; };
    const Case cases[] = {
        {"ring of 6, left/stay/right: beta ln 3/(1-gamma)", ring(6, kGamma), std::log(3.0)},
        {"4x4 torus, 5 actions: beta ln 5/(1-gamma)", make_grid(4, 4, 0.0, kGamma, true), std::log(5.0)},
        {"2-state binary symmetric channel p = 0.2: beta (ln 2 - H(p))/(1-gamma)", bsc, std::log(2.0) - h_nats},
    };
    for (const auto& c : cases) {
      const Eigen::VectorXd v = value_iteration(c.mdp, {Operator::Empowered, 0.0, kBeta, kInner}, kTol).V;
      const double expected = kBeta * c.capacity_nats / (1 - kGamma);
      r.near(cat(c.what, ", max_s |V - expected|"), 0.0, std::max(std::abs(max_of(v) - expected), std::abs(min_of(v) - expected)),
             kTol + kInner / (1 - kGamma));
    }
  }

  // 2-state, 2-action MDP: operator fixed point vs brute force over pi(a0|s0) x pi(a0|s1).
  {
    Mdp m(2, 2, 0.8);
    const double P[2][2][2] = {{{0.9, 0.1}, {0.2, 0.8}}, {{0.7, 0.3}, {0.1, 0.9}}};
    const double R[2][2] = {{1.0, 0.6}, {0.2, 0.5}};
    for (int s = 0; s < 2; ++s)
      for (int a = 0; a < 2; ++a) {
        for (int n = 0; n < 2; ++n) m.P(s, a, n) = P[s][a][n];
        m.R(s, a) = R[s][a];
      }
    constexpr double kAlpha = 1.0, kBeta = 0.5;
    const Solution sol = value_iteration(m, {Operator::Empowered, kAlpha, kBeta, kInner}, kTol);
    // The optimal policy maximises V(s0) and V(s1) at once, so it maximises their sum. Grid search
    // on [0,1]^2, then two refinements around the best point.
    std::array<double, 2> best{0.5, 0.5};
    double best_sum = -INFINITY, h = 1e-3;
    std::array<double, 2> lo{0.0, 0.0};
    int n = 1000;
    double lipschitz = 0.0;
    for (int round = 0; round < 3; ++round) {
      std::array<double, 2> round_best = best;
      double round_sum = -INFINITY;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const std::array<double, 2> x{std::clamp(lo[0] + i * h, 0.0, 1.0), std::clamp(lo[1] + j * h, 0.0, 1.0)};
          const auto v = two_state_value(m, kAlpha, kBeta, x);
          if (v[0] + v[1] > round_sum) {
            round_sum = v[0] + v[1];
            round_best = x;
          }
        }
      best = round_best;
      best_sum = round_sum;
      // The sum's local Lipschitz constant at the final resolution, from the 8 grid neighbours.
      lipschitz = 0.0;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          if (!di && !dj) continue;
          const auto v = two_state_value(m, kAlpha, kBeta, {best[0] + di * h, best[1] + dj * h});
          lipschitz = std::max(lipschitz, std::abs(v[0] + v[1] - best_sum) / (h * std::hypot(di, dj)));
        }
      lo = {best[0] - 2 * h, best[1] - 2 * h};
      h /= 50;
      n = 200;
    }
    h *= 50;  // the last resolution used
    const double grid_tol = lipschitz * h * std::sqrt(2.0);
    const double op_sum = sol.V[0] + sol.V[1];
    // The operator's V is within kTol + kInner/(1-gamma) of V* per state; no grid policy beats V*.
    const double op_tol = 2 * (kTol + kInner / (1 - m.gamma));
    r.at_least("2-state MDP: V(s0) + V(s1) of the operator >= best on the policy grid", best_sum, op_sum, op_tol);
    r.at_most("2-state MDP: V(s0) + V(s1) of the operator - grid best (within grid resolution)", grid_tol, op_sum - best_sum, op_tol);
    r.near("2-state MDP: maximising policy pi(a0|s0) vs grid argmax", best[0], sol.pi(0, 0), 1e-3);
    r.near("2-state MDP: maximising policy pi(a0|s1) vs grid argmax", best[1], sol.pi(1, 0), 1e-3);
    r.detail["two_state"] = {{"operator_V", {sol.V[0], sol.V[1]}}, {"grid_best_sum", best_sum},
                             {"grid_argmax", {best[0], best[1]}}, {"operator_pi_a0", {sol.pi(0, 0), sol.pi(1, 0)}},
                             {"final_grid_step", h}, {"local_lipschitz", lipschitz}};
  }
  return r;
}

}  // namespace rlrepro::checks
