#include "tabular/sparsemax.hpp"

#include <algorithm>
#include <functional>
#include <vector>

#include "core/error.hpp"

namespace rlrepro::tabular {

SparsemaxResult sparsemax(std::span<const double> z, std::span<double> p) {
  if (z.empty() || p.size() != z.size()) fail("sparsemax: need non-empty z and p of equal length, got ", z.size(), " and ", p.size());
  std::vector<double> sorted(z.begin(), z.end());
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  SparsemaxResult r;
  double prefix = 0.0, support_sum = 0.0;
  for (size_t k = 1; k <= sorted.size(); ++k) {
    prefix += sorted[k - 1];
    if (1.0 + double(k) * sorted[k - 1] > prefix) {
      r.support_size = int(k);
      support_sum = prefix;
    }
  }
  r.tau = (support_sum - 1.0) / r.support_size;
  double squares = 0.0;
  for (size_t i = 0; i < z.size(); ++i) {
    p[i] = std::max(z[i] - r.tau, 0.0);
    if (z[i] > r.tau) squares += z[i] * z[i] - r.tau * r.tau;
  }
  r.spmax = 0.5 * squares + 0.5;
  return r;
}

double spmax(std::span<const double> z) {
  std::vector<double> p(z.size());
  return sparsemax(z, p).spmax;
}

}  // namespace rlrepro::tabular
