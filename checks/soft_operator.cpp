// Check 1: the soft (Shannon) Bellman operator. Expected values: the fixed point from two different
// algorithms (value vs policy iteration), the contraction modulus gamma (Banach), and the gap bounds
// of regularised MDPs (Geist, Scherrer & Pietquin 2019: Shannon entropy lies in [0, ln|A|]).
#include <cmath>

#include "checks/checks.hpp"
#include "checks/common.hpp"
#include "tabular/generators.hpp"
#include "tabular/operators.hpp"

namespace rlrepro::checks {

using namespace tabular;

CheckResult check_soft_operator(const SoftCheckOptions& o) {
  CheckResult r = begin_check("soft-operator");
  constexpr int kGarnets = 5, kPairs = 200;
  constexpr double kTol = 1e-10;
  const OperatorParams soft{Operator::Soft, o.alpha};
  const OperatorParams hard{Operator::Hard};
  double vi_pi = 0.0, ratio = 0.0, gap_lo = INFINITY, gap_hi = -INFINITY, loss_lo = INFINITY, loss_hi = -INFINITY;
  double bound = 0.0, gamma = 0.0;
  Rng rng(o.seed);
  for (int g = 0; g < kGarnets; ++g) {
    const Mdp mdp = make_garnet(10, 4, 3, o.seed * 100 + g, 0.9);
    gamma = mdp.gamma;
    bound = o.bound_scale * o.alpha * std::log(double(mdp.actions)) / (1.0 - mdp.gamma);
    const Solution vi = value_iteration(mdp, soft, kTol);
    const Solution pi = policy_iteration(mdp, soft, kTol);
    vi_pi = std::max(vi_pi, sup_distance(vi.V, pi.V));
    for (int k = 0; k < kPairs; ++k) {
      const Eigen::VectorXd v1 = random_vector(rng, mdp.states, -10, 10), v2 = random_vector(rng, mdp.states, -10, 10);
      ratio = std::max(ratio, sup_distance(apply_operator(mdp, v1, soft).V, apply_operator(mdp, v2, soft).V) / sup_distance(v1, v2));
    }
    const Solution opt = value_iteration(mdp, hard, kTol);
    const Eigen::VectorXd gap = vi.V - opt.V;
    const Eigen::VectorXd loss = opt.V - true_return(mdp, vi.pi);  // what the softmax policy gives up
    gap_lo = std::min(gap_lo, min_of(gap));
    gap_hi = std::max(gap_hi, max_of(gap));
    loss_lo = std::min(loss_lo, min_of(loss));
    loss_hi = std::max(loss_hi, max_of(loss));
  }
  // Both solutions are within kTol of the fixed point, so they differ by at most 2 kTol.
  r.near("sup |V_value_iteration - V_policy_iteration| (same fixed point)", 0.0, vi_pi, 2 * kTol);
  r.at_most("max over random V pairs of |TV1 - TV2|_inf / |V1 - V2|_inf (<= gamma)", gamma, ratio, 1e-12);
  r.within("min_s V*_soft - V* (in [0, alpha ln|A|/(1-gamma)])", 0.0, bound, gap_lo, 2 * kTol);
  r.within("max_s V*_soft - V* (in [0, alpha ln|A|/(1-gamma)])", 0.0, bound, gap_hi, 2 * kTol);
  r.within("min_s V* - V^softmax (true return, in [0, gap bound])", 0.0, bound, loss_lo, 2 * kTol);
  r.within("max_s V* - V^softmax (true return, in [0, gap bound])", 0.0, bound, loss_hi, 2 * kTol);
  r.detail = {{"garnets", kGarnets}, {"states", 10}, {"actions", 4}, {"branching", 3}, {"gamma", gamma},
              {"alpha", o.alpha}, {"random_pairs_per_garnet", kPairs}, {"gap_bound", bound}};
  return r;
}

}  // namespace rlrepro::checks
