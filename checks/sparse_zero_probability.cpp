// Check 3: sparse policies put exact zeros on clearly dominated actions; softmax never does.
// Expected values from the threshold rule: with z = Q/alpha, tau >= z_max - 1 (the top entry alone
// already satisfies 1 + z_(1) > z_(1), and adding entries only raises tau), so any action with
// Q(s,a) <= max_b Q(s,b) - alpha has sparsemax probability exactly 0. Softmax is exp(.) > 0.
#include <cmath>

#include "checks/checks.hpp"
#include "tabular/generators.hpp"
#include "tabular/operators.hpp"

namespace rlrepro::checks {

using namespace tabular;

CheckResult check_sparse_zero_probability() {
  CheckResult r = begin_check("sparse-zero-probability");
  constexpr double kAlpha = 0.5, kTol = 1e-10;
  // A Garnet with 4 actions plus a fifth that copies action 0's transitions with reward lowered by
  // 2 alpha: its Q is exactly 2 alpha below action 0's, so it is clearly dominated in every state.
  const Mdp base = make_garnet(12, 4, 3, 31, 0.9);
  Mdp mdp(base.states, base.actions + 1, base.gamma);
  for (int s = 0; s < mdp.states; ++s)
    for (int a = 0; a <= base.actions; ++a) {
      const int src = a < base.actions ? a : 0;
      for (int n = 0; n < mdp.states; ++n) mdp.P(s, a, n) = base.P(s, src, n);
      mdp.R(s, a) = base.R(s, src) - (a < base.actions ? 0.0 : 2 * kAlpha);
    }
  const Solution sparse = value_iteration(mdp, {Operator::Sparse, kAlpha}, kTol);
  const Solution soft = value_iteration(mdp, {Operator::Soft, kAlpha}, kTol);
  int dominated = 0, dominated_nonzero = 0, sparse_zeros = 0;
  double soft_min = INFINITY, soft_dominated_min = INFINITY;
  for (int s = 0; s < mdp.states; ++s) {
    double qmax = -INFINITY;
    for (int a = 0; a < mdp.actions; ++a) qmax = std::max(qmax, sparse.Q(s, a));
    for (int a = 0; a < mdp.actions; ++a) {
      // A margin of 2 kTol keeps rounding in Q from deciding membership.
      if (sparse.Q(s, a) <= qmax - kAlpha - 2 * kTol) {
        ++dominated;
        dominated_nonzero += sparse.pi(s, a) != 0.0;
      }
      sparse_zeros += sparse.pi(s, a) == 0.0;
      soft_min = std::min(soft_min, soft.pi(s, a));
      if (a == base.actions) soft_dominated_min = std::min(soft_dominated_min, soft.pi(s, a));
    }
  }
  r.at_least("dominated (state, action) pairs found (>= one per state: the lowered copy)", mdp.states, dominated, 0.0);
  r.near("dominated pairs with sparse probability not exactly 0", 0.0, dominated_nonzero, 0.0);
  r.holds("softmax probability > 0 for every (state, action)", soft_min > 0.0);
  r.detail = {{"states", mdp.states}, {"actions", mdp.actions}, {"alpha", kAlpha},
              {"sparse_exact_zeros", sparse_zeros}, {"softmax_min_probability", soft_min},
              {"softmax_min_probability_of_lowered_copy", soft_dominated_min}};
  return r;
}

}  // namespace rlrepro::checks
