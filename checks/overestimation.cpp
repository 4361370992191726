// Check 8: over-estimation by the max operator (the D3QN paper's DQN vs Double DQN claim).
// (a) Monte Carlo with known truth: K actions of true value 0, each estimated by one N(0, 1) sample.
//     The single estimator max_a X_a has mean E[max of K standard normals], computed here by
//     quadrature of x K phi(x) Phi(x)^(K-1) (for K = 2 it is 1/sqrt(pi)); the double estimator
//     Y_{argmax X} (independent second sample) has mean 0. Tolerance: 4 Monte-Carlo standard errors.
// (b) Sutton & Barto, Example 6.7 (Figure 6.5): from A, 'right' ends with reward 0 and 'left' moves to B
//     (reward 0); B has 10 actions, each ending with reward N(-0.1, 1). epsilon = 0.1, step size 0.1,
//     gamma = 1, Q = 0 initially, ties broken at random. Q-learning takes 'left' far more often than
//     Double Q-learning in early episodes (the optimum is epsilon/2 = 5%).
#include <cmath>
#include <vector>

#include "checks/checks.hpp"
#include "checks/common.hpp"

namespace rlrepro::checks {

namespace {

double expected_max_of_normals(int k) {
  // Simpson's rule on [-12, 12]; the integrand is smooth and negligible outside.
  constexpr int kSteps = 20000;
  const double lo = -12, hi = 12, h = (hi - lo) / kSteps;
  auto f = [k](double x) {
    const double phi = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
    const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
    return x * k * phi * std::pow(cdf, k - 1);
  };
  double s = f(lo) + f(hi);
  for (int i = 1; i < kSteps; ++i) s += (i % 2 ? 4 : 2) * f(lo + i * h);
  return s * h / 3;
}

struct MeanSe {
  double mean, se;
};
MeanSe mean_se(double sum, double sum_sq, long n) {
  const double mean = sum / double(n);
  const double var = (sum_sq - double(n) * mean * mean) / double(n - 1);
  return {mean, std::sqrt(var / double(n))};
}

int argmax_random_ties(const double* q, int n, Rng& rng) {
  int best = 0, ties = 1;
  for (int a = 1; a < n; ++a) {
    if (q[a] > q[best]) {
      best = a;
      ties = 1;
    } else if (q[a] == q[best] && rng.uniform_int(uint64_t(++ties)) == 0) {
      best = a;  // reservoir sampling over the tied maxima
    }
  }
  return best;
}

// Fraction of 'left' at A per episode, averaged over runs. double_q selects Double Q-learning.
std::vector<double> maximisation_bias(bool double_q, int runs, int episodes, double stddev, Rng rng) {
  constexpr int kB = 10, kLeft = 0;
  constexpr double kEps = 0.1, kStep = 0.1, kMean = -0.1;
  std::vector<double> left(episodes, 0.0);
  for (int run = 0; run < runs; ++run) {
    double qa[2][2] = {{0, 0}, {0, 0}}, qb[2][kB] = {};  // [estimator][action]; Q-learning uses [0]
    for (int ep = 0; ep < episodes; ++ep) {
      auto choose = [&](const double* q0, const double* q1, int n) {
        if (rng.uniform() < kEps) return int(rng.uniform_int(uint64_t(n)));
        double sum[kB];
        for (int a = 0; a < n; ++a) sum[a] = double_q ? q0[a] + q1[a] : q0[a];
        return argmax_random_ties(sum, n, rng);
      };
      const int a = choose(qa[0], qa[1], 2);
      if (a != kLeft) {  // 'right': terminal, reward 0
        const int e = double_q ? int(rng.uniform_int(2)) : 0;
        qa[e][a] += kStep * (0.0 - qa[e][a]);
        continue;
      }
      left[ep] += 1.0;
      // A --left--> B, reward 0: target max_b Q(B, b) (Q-learning) or Q_other(B, argmax Q_e(B, .)).
      const int e = double_q ? int(rng.uniform_int(2)) : 0;
      const int b_star = argmax_random_ties(qb[e], kB, rng);
      const double target = double_q ? qb[1 - e][b_star] : qb[0][b_star];
      qa[e][kLeft] += kStep * (target - qa[e][kLeft]);
      const int b = choose(qb[0], qb[1], kB);
      const double reward = kMean + stddev * rng.normal();
      const int eb = double_q ? int(rng.uniform_int(2)) : 0;
      qb[eb][b] += kStep * (reward - qb[eb][b]);
    }
  }
  for (auto& x : left) x /= runs;
  return left;
}

}  // namespace

CheckResult check_overestimation(const OverestimationCheckOptions& o) {
  CheckResult r = begin_check("overestimation");
  Rng rng(o.seed);

  for (int k : {2, 10}) {
    constexpr long kTrials = 200000;
    double s1 = 0, s1q = 0, s2 = 0, s2q = 0;
    std::vector<double> x(k), y(k);
    for (long t = 0; t < kTrials; ++t) {
      for (int a = 0; a < k; ++a) {
        x[a] = rng.normal();
        y[a] = rng.normal();
      }
      int best = 0;
      for (int a = 1; a < k; ++a)
        if (x[a] > x[best]) best = a;
      s1 += x[best];
      s1q += x[best] * x[best];
      s2 += y[best];
      s2q += y[best] * y[best];
    }
    const MeanSe single = mean_se(s1, s1q, kTrials), dbl = mean_se(s2, s2q, kTrials);
    const double truth = expected_max_of_normals(k);
    r.near(cat("K = ", k, ": mean of max_a X_a (single estimator) vs E[max of K N(0,1)] by quadrature"), truth, single.mean, 4 * single.se);
    r.near(cat("K = ", k, ": mean of Y_argmax X (double estimator) vs the true value 0"), 0.0, dbl.mean, 4 * dbl.se);
    if (k == 2) r.detail["closed_form_K2"] = {{"one_over_sqrt_pi", 1 / std::sqrt(M_PI)}, {"quadrature", truth}};
  }

  constexpr int kRuns = 4000, kEpisodes = 100, kEarly = 50;
  const auto q = maximisation_bias(false, kRuns, kEpisodes, o.b_reward_stddev, rng.derive(1));
  const auto dq = maximisation_bias(true, kRuns, kEpisodes, o.b_reward_stddev, rng.derive(2));
  double q_early = 0, dq_early = 0;
  for (int e = 0; e < kEarly; ++e) {
    q_early += q[e] / kEarly;
    dq_early += dq[e] / kEarly;
  }
  // Each episode's fraction is a mean of kRuns Bernoullis; the early mean averages kEarly of them
  // (correlated within a run), so its standard error is at most sqrt(0.25 / kRuns).
  const double se = std::sqrt(0.25 / kRuns) * std::sqrt(2.0);
  r.at_least("maximisation-bias MDP, episodes 1-50: left fraction of Q-learning - Double Q-learning (> 4 SE)", 4 * se, q_early - dq_early, 0.0);
  r.at_least("maximisation-bias MDP, episodes 1-50: Q-learning / Double Q-learning left fraction (>= 2, 'well above')", 2.0, q_early / dq_early, 0.0);
  std::vector<double> q10, dq10;
  for (int e = 0; e < kEpisodes; e += 10) {
    q10.push_back(q[e]);
    dq10.push_back(dq[e]);
  }
  r.detail["maximisation_bias"] = {{"runs", kRuns}, {"episodes", kEpisodes}, {"b_reward_stddev", o.b_reward_stddev},
                                   {"q_learning_left_early", q_early}, {"double_q_left_early", dq_early},
                                   {"optimal_left_fraction", 0.05}, {"q_learning_every_10th_episode", q10},
                                   {"double_q_every_10th_episode", dq10}};
  return r;
}

}  // namespace rlrepro::checks
