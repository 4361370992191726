#include "stats/mann_whitney.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <boost/math/distributions/normal.hpp>

#include "core/error.hpp"

namespace rlrepro::stats {

namespace {

struct RankSummary {
  double rank_sum_x = 0.0;
  double tie_term = 0.0;  // sum over tie groups of t^3 - t
  bool has_ties = false;
};

RankSummary rank_samples(std::span<const double> x, std::span<const double> y) {
  const size_t n = x.size() + y.size();
  std::vector<double> values(n);
  std::copy(x.begin(), x.end(), values.begin());
  std::copy(y.begin(), y.end(), values.begin() + static_cast<std::ptrdiff_t>(x.size()));
  for (double v : values)
    if (!std::isfinite(v)) fail("mann_whitney_u: the samples contain a non-finite value");
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  RankSummary s;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    // Ranks i+1 .. j share their average (scipy.stats.rankdata's "average" method).
    const double mid_rank = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k)
      if (order[k] < x.size()) s.rank_sum_x += mid_rank;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) s.has_ties = true;
    s.tie_term += t * t * t - t;
    i = j;
  }
  return s;
}

// Coefficients of the Gaussian binomial [m+n choose m]_q: entry k counts the rank assignments with
// U = k. Built as prod_{i=1..m} (1 - q^(n+i)) / (1 - q^i); every partial product is itself a
// Gaussian binomial, so all values stay nonnegative integers, held exactly in long double.
std::vector<long double> u_null_counts(int m, int n) {
  const size_t top = static_cast<size_t>(m) * static_cast<size_t>(n);
  std::vector<long double> c(top + static_cast<size_t>(m) + 1, 0.0L);
  c[0] = 1.0L;
  size_t degree = 0;
  for (int i = 1; i <= m; ++i) {
    const size_t s = static_cast<size_t>(n + i);
    for (size_t j = degree + s; j >= s; --j) c[j] -= c[j - s];
    const size_t d = static_cast<size_t>(i);
    for (size_t j = d; j <= degree + s; ++j) c[j] += c[j - d];
    degree += static_cast<size_t>(n);
  }
  c.resize(top + 1);
  return c;
}

}  // namespace

double mann_whitney_exact_sf(int64_t k, int m, int n) {
  if (m < 1 || n < 1) fail("mann_whitney_exact_sf: sample sizes must be positive (got ", m, ", ", n, ")");
  const int64_t top = static_cast<int64_t>(m) * n;
  if (k <= 0) return 1.0;
  if (k > top) return 0.0;
  const auto c = u_null_counts(std::min(m, n), std::max(m, n));
  long double total = 0.0L;
  for (long double v : c) total += v;
  // Sum the shorter tail so the result is a ratio of exact integers either way.
  long double tail = 0.0L;
  if (2 * k > top) {
    for (int64_t j = k; j <= top; ++j) tail += c[static_cast<size_t>(j)];
  } else {
    long double below = 0.0L;
    for (int64_t j = 0; j < k; ++j) below += c[static_cast<size_t>(j)];
    tail = total - below;
  }
  return static_cast<double>(tail / total);
}

MannWhitneyResult mann_whitney_u(std::span<const double> x, std::span<const double> y, Alternative alternative,
                                 MwuMethod method, bool use_continuity) {
  if (x.empty() || y.empty())
    fail("mann_whitney_u: both samples need at least one value (got ", x.size(), " and ", y.size(), ")");
  const RankSummary ranks = rank_samples(x, y);
  const double n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
  const double u1 = ranks.rank_sum_x - n1 * (n1 + 1.0) / 2.0;
  const double u2 = n1 * n2 - u1;

  MannWhitneyResult r;
  r.u = u1;
  r.has_ties = ranks.has_ties;
  double u = u1, factor = 1.0;
  if (alternative == Alternative::less) u = u2;  // by symmetry, the upper tail of U_y
  if (alternative == Alternative::two_sided) u = std::max(u1, u2), factor = 2.0;

  if (method == MwuMethod::automatic)
    method = ((x.size() > 8 && y.size() > 8) || ranks.has_ties) ? MwuMethod::asymptotic : MwuMethod::exact;
  r.method = method;
  double p = 1.0;
  if (method == MwuMethod::exact) {
    if (ranks.has_ties)
      fail("mann_whitney_u: the exact method assumes no ties, but the samples share values; use asymptotic");
    p = mann_whitney_exact_sf(static_cast<int64_t>(std::llround(u)), static_cast<int>(x.size()),
                              static_cast<int>(y.size()));
  } else {
    const double n = n1 + n2;
    const double s = std::sqrt(n1 * n2 / 12.0 * ((n + 1.0) - ranks.tie_term / (n * (n - 1.0))));
    double numerator = u - n1 * n2 / 2.0;
    if (use_continuity) numerator -= 0.5;
    if (s > 0.0) {
      r.z = numerator / s;
      p = boost::math::cdf(boost::math::complement(boost::math::normal(), r.z));
    } else {
      // Every value tied: no evidence either way (scipy's z = -0.5/0 = -inf gives the same p).
      r.z = -std::numeric_limits<double>::infinity();
      p = 1.0;
    }
  }
  r.p = std::clamp(p * factor, 0.0, 1.0);
  return r;
}

double probability_of_improvement(std::span<const double> x, std::span<const double> y) {
  if (x.empty() || y.empty())
    fail("probability_of_improvement: both samples need at least one value (got ", x.size(), " and ", y.size(), ")");
  const RankSummary ranks = rank_samples(x, y);
  const double n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
  return (ranks.rank_sum_x - n1 * (n1 + 1.0) / 2.0) / (n1 * n2);
}

}  // namespace rlrepro::stats
