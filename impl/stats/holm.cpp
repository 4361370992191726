#include "stats/holm.hpp"

#include <algorithm>
#include <numeric>

#include "core/error.hpp"

namespace rlrepro::stats {

std::vector<double> holm_adjust(std::span<const double> p_values) {
  const size_t m = p_values.size();
  for (size_t i = 0; i < m; ++i)
    if (!(p_values[i] >= 0.0 && p_values[i] <= 1.0))
      fail("holm_adjust: p-value ", i, " is ", p_values[i], ", outside [0, 1]");
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m);
  double running_max = 0.0;
  for (size_t rank = 0; rank < m; ++rank) {
    const double scaled = std::min(1.0, static_cast<double>(m - rank) * p_values[order[rank]]);
    running_max = std::max(running_max, scaled);
    adjusted[order[rank]] = running_max;
  }
  return adjusted;
}

}  // namespace rlrepro::stats
