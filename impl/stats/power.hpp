#pragma once
// Statistical power of the one-sided Welch t-test and the number of seeds it needs, following
// Colas, Sigaud & Oudeyer 2018 ("How many random seeds?"): with N seeds per algorithm, sample
// standard deviations s1, s2 and a true mean difference eps > 0, the type-II error is
//   beta = T_nu(t_{1-alpha,nu} - t_eps),  nu = (s1^2 + s2^2)^2 (N - 1) / (s1^4 + s2^4),
//   t_eps = eps / sqrt((s1^2 + s2^2) / N),
// and the power is 1 - beta. (This shifts a central t instead of using the noncentral t, so it is an
// approximation; `rlrepro stats calibrate` measures how good it is.) Below it, the power and seeds
// needed of the margin tests (TOST, non-inferiority) of stats/equivalence.hpp.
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

// Power of the margin tests of stats/equivalence.hpp at a true difference delta = mean_1 - mean_2,
// planning standard deviations std_1, std_2 and sizes n_1, n_2, with the standard error
// sigma_d = sqrt(std_1^2/n_1 + std_2^2/n_2) and nu = the Welch–Satterthwaite df of those values.
// Both take Satterthwaite's model of the estimated standard error, se^2 ~ sigma_d^2 chi^2_nu / nu,
// independent of the estimated difference d ~ N(delta, sigma_d^2), and the critical value
// t_c = t_{1-alpha, nu} at that fixed nu. Under this model both are exact (no normal or Bonferroni
// shortcut); the model itself is exact for the pooled t-test (equal variances, nu = n_1 + n_2 - 2)
// and an approximation for Welch's test, whose df is itself estimated.
//
// Non-inferiority (reject d <= -margin): the noncentral t in closed form,
//   power = P(T'_{nu, lambda} > t_c),  lambda = (delta + margin) / sigma_d  (Boost.Math non_central_t).
double noninferiority_power(double delta, double std_1, int n_1, double std_2, int n_2, double margin,
                            double alpha);
// TOST over (-margin, +margin) (reject both one-sided nulls): with S = se / sigma_d,
//   power = E_S[ max(0, Phi((margin - delta)/sigma_d - t_c S) - Phi((-margin - delta)/sigma_d + t_c S)) ],
// the joint probability of the two rejections (Owen 1965's form for the two one-sided noncentral t
// events), integrated over the scaled-chi density of S by adaptive Gauss–Kronrod quadrature. It is
// at most the smaller one-sided power and at least their sum minus 1 (the common Bonferroni-type
// approximation, which undershoots badly when sigma_d is not small against the margin).
double tost_power(double delta, double std_1, int n_1, double std_2, int n_2, double margin, double alpha);

enum class MarginTest { tost, noninferiority };
// The smallest N >= 2 seeds per group whose power reaches the target at the true difference delta.
// Unreachable (reached = false) when delta lies on the wrong side of the margin (|delta| >= margin for
// TOST, delta <= -margin for non-inferiority): the power then tends to at most alpha.
SeedsNeeded margin_seeds_needed(MarginTest test, double delta, double std_1, double std_2, double margin,
                                double alpha = 0.05, double target_power = 0.8, int max_seeds = 10000);

}  // namespace rlrepro::stats
