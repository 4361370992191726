// Check 9: generalised advantage estimation. Expected values: a hand-worked rollout (numbers worked
// out in the comments below), Monte-Carlo returns and TD errors computed step by step here, and a
// brute-force forward sum A_t = sum_l (gamma lambda)^l delta_{t+l} within each episode segment.
#include <cmath>
#include <vector>

#include "algos/gae.hpp"
#include "checks/checks.hpp"
#include "checks/common.hpp"

namespace rlrepro::checks {

namespace {

struct Rollout {
  std::vector<double> reward, value, next_value;
  std::vector<uint8_t> terminated, truncated;
};

double max_err(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

void run_gae(const Rollout& ro, double gamma, double lambda, std::vector<double>& adv, std::vector<double>& ret) {
  adv.assign(ro.reward.size(), 0.0);
  ret.assign(ro.reward.size(), 0.0);
  algos::compute_gae<double>(ro.reward, ro.value, ro.next_value, ro.terminated, ro.truncated, gamma, lambda, adv, ret);
}

}  // namespace

CheckResult check_gae() {
  CheckResult r = begin_check("gae");
  // Hand-worked rollout, gamma = 0.9: episode 1 is steps 0-2 and terminates at step 2; episode 2 is
  // steps 3-4 and is truncated by a time limit at step 4 with V(final observation) = 10.
  //   r = [1, 2, 3, 4, 5], V(s_t) = [0.5, 1, 1.5, 2, 2.5], next values = [1, 1.5, (unused), 2.5, 10].
  // lambda = 1 (Monte Carlo, bootstrapped at the truncation):
  //   G2 = 3, G1 = 2 + 0.9 * 3 = 4.7, G0 = 1 + 0.9 * 4.7 = 5.23; G4 = 5 + 0.9 * 10 = 14, G3 = 4 + 0.9 * 14 = 16.6
  //   A = G - V = [4.73, 3.7, 1.5, 14.6, 11.5]
  // lambda = 0 (TD errors): d0 = 1 + 0.9 - 0.5 = 1.4, d1 = 2 + 1.35 - 1 = 2.35, d2 = 3 - 1.5 = 1.5,
  //   d3 = 4 + 2.25 - 2 = 4.25, d4 = 5 + 9 - 2.5 = 11.5.
  // Treating the truncation as terminal would give A4 = 5 - 2.5 = 2.5 instead of 11.5.
  const Rollout hand{{1, 2, 3, 4, 5}, {0.5, 1, 1.5, 2, 2.5}, {1, 1.5, 99, 2.5, 10}, {0, 0, 1, 0, 0}, {0, 0, 0, 0, 1}};
  std::vector<double> adv, ret;
  run_gae(hand, 0.9, 1.0, adv, ret);
  r.near("hand-worked rollout, lambda = 1: max |A - (G - V)|, G = [5.23, 4.7, 3, 16.6, 14]", 0.0,
         max_err(adv, {4.73, 3.7, 1.5, 14.6, 11.5}), 1e-12);
  r.near("hand-worked rollout, lambda = 1: max |returns - G|", 0.0, max_err(ret, {5.23, 4.7, 3, 16.6, 14}), 1e-12);
  run_gae(hand, 0.9, 0.0, adv, ret);
  r.near("hand-worked rollout, lambda = 0: max |A - TD errors [1.4, 2.35, 1.5, 4.25, 11.5]|", 0.0,
         max_err(adv, {1.4, 2.35, 1.5, 4.25, 11.5}), 1e-12);
  // The value 99 at the terminated step must not leak in: change it and nothing may move.
  Rollout changed = hand;
  changed.next_value[2] = -1e6;
  std::vector<double> adv2, ret2;
  run_gae(changed, 0.9, 0.0, adv2, ret2);
  r.near("next value at a terminated step is ignored (max change of A)", 0.0, max_err(adv, adv2), 0.0);

  // Random rollouts with terminations and truncations: lambda = 1 vs Monte-Carlo returns, lambda = 0
  // vs TD errors, lambda = 0.95 vs the forward sum, each computed here step by step.
  Rng rng(9);
  double mc_err = 0.0, td_err = 0.0, fwd_err = 0.0;
  for (int k = 0; k < 50; ++k) {
    const int n = 1 + int(rng.uniform_int(40));
    const double gamma = rng.uniform(0.5, 1.0);
    Rollout ro;
    std::vector<double> v(n + 1);
    for (auto& x : v) x = rng.normal();
    for (int t = 0; t < n; ++t) {
      const bool term = rng.uniform() < 0.1, trunc = !term && rng.uniform() < 0.1;
      ro.reward.push_back(rng.normal());
      ro.value.push_back(v[t]);
      ro.terminated.push_back(term);
      ro.truncated.push_back(trunc || t == n - 1);  // the rollout's end cuts like a time limit
      ro.next_value.push_back(trunc ? rng.normal() : v[t + 1]);  // truncated: V(final observation)
    }
    std::vector<double> delta(n), mc(n);
    for (int t = 0; t < n; ++t) delta[t] = ro.reward[t] + (ro.terminated[t] ? 0.0 : gamma * ro.next_value[t]) - ro.value[t];
    for (int t = n - 1; t >= 0; --t) {
      const bool end = ro.terminated[t] || ro.truncated[t];
      const double tail = ro.terminated[t] ? 0.0 : end ? ro.next_value[t] : mc[t + 1];
      mc[t] = ro.reward[t] + gamma * tail;
    }
    std::vector<double> mc_adv(n), fwd(n);
    for (int t = 0; t < n; ++t) {
      mc_adv[t] = mc[t] - ro.value[t];
      double sum = 0.0, w = 1.0;
      for (int l = t; l < n; ++l) {
        sum += w * delta[l];
        if (ro.terminated[l] || ro.truncated[l]) break;
        w *= gamma * 0.95;
      }
      fwd[t] = sum;
    }
    run_gae(ro, gamma, 1.0, adv, ret);
    mc_err = std::max(mc_err, max_err(adv, mc_adv));
    run_gae(ro, gamma, 0.0, adv, ret);
    td_err = std::max(td_err, max_err(adv, delta));
    run_gae(ro, gamma, 0.95, adv, ret);
    fwd_err = std::max(fwd_err, max_err(adv, fwd));
  }
  r.near("50 random rollouts, lambda = 1: max |A - (Monte-Carlo return - V)|", 0.0, mc_err, 1e-10);
  r.near("50 random rollouts, lambda = 0: max |A - TD error|", 0.0, td_err, 1e-12);
  r.near("50 random rollouts, lambda = 0.95: max |A - forward sum of (gamma lambda)^l delta|", 0.0, fwd_err, 1e-10);
  return r;
}

}  // namespace rlrepro::checks
