#pragma once
// Statistical power of the one-sided Welch t-test and the number of seeds it needs, following
// Colas, Sigaud & Oudeyer 2018 ("How many random seeds?"): with N seeds per algorithm, sample
// standard deviations s1, s2 and a true mean difference eps > 0, the type-II error is
//   beta = T_nu(t_{1-alpha,nu} - t_eps),  nu = (s1^2 + s2^2)^2 (N - 1) / (s1^4 + s2^4),
//   t_eps = eps / sqrt((s1^2 + s2^2) / N),
// and the power is 1 - beta. (This shifts a central t instead of using the noncentral t, so it is an
// approximation; `rlrepro stats calibrate` measures how good it is.)
namespace rlrepro::stats {

// Colas' formula, N seeds for each algorithm.
double welch_power(double effect, double std_1, double std_2, int seeds, double alpha = 0.05);
// The same construction for unequal sizes: nu is the Welch–Satterthwaite df of (s1^2, n1, s2^2, n2)
// and t_eps = eps / sqrt(s1^2/n1 + s2^2/n2); it reduces to Colas' formula when n1 = n2.
double welch_power(double effect, double std_1, int n_1, double std_2, int n_2, double alpha);

struct SeedsNeeded {
  bool reached = false;  // false: no N up to the search limit reaches the target (e.g. effect <= 0)
  int seeds = 0;         // the smallest N >= 2 whose power reaches the target (when reached)
  double power = 0.0;    // the power at that N (or at the search limit)
};

SeedsNeeded seeds_needed(double effect, double std_1, double std_2, double alpha = 0.05, double target_power = 0.8,
                         int max_seeds = 10000);

}  // namespace rlrepro::stats
