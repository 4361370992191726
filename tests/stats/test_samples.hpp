#pragma once
// Random per-seed samples for the SciPy comparisons: many sizes (3..10 where exact methods apply,
// larger ones for the asymptotic regime), continuous values at varied scales, and integer-valued
// samples that produce ties.
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/rng.hpp"

namespace rlrepro::stats::testing {

inline std::vector<double> draw_sample(Rng& rng, int n, bool with_ties) {
  std::vector<double> v(static_cast<size_t>(n));
  const double location = rng.uniform(-50.0, 50.0);
  const double scale = std::exp(rng.uniform(std::log(0.1), std::log(100.0)));
  for (double& x : v) x = with_ties ? static_cast<double>(rng.uniform_int(7)) : rng.normal(location, scale);
  return v;
}

struct SamplePair {
  std::vector<double> x, y;
};

// Every size pair in sizes x sizes, each drawn continuous (and, when asked, once more with ties).
inline std::vector<SamplePair> sample_pairs(Rng rng, const std::vector<int>& sizes, bool also_ties) {
  std::vector<SamplePair> pairs;
  for (int nx : sizes)
    for (int ny : sizes) {
      pairs.push_back({draw_sample(rng, nx, false), draw_sample(rng, ny, false)});
      // Shift y so that some pairs differ clearly and p-values span many orders of magnitude.
      const double shift = rng.uniform(-3.0, 3.0) * std::abs(pairs.back().x[0] - pairs.back().x[1]);
      for (double& v : pairs.back().y) v = pairs.back().x[0] + shift + (v - pairs.back().y[0]);
      if (also_ties) pairs.push_back({draw_sample(rng, nx, true), draw_sample(rng, ny, true)});
    }
  return pairs;
}

// |a - b| <= rel * max(|b|, floor): relative comparison that tolerates b == 0 via a floor.
inline bool close_rel(double a, double b, double rel, double floor = 0.0) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= rel * std::max(std::abs(b), floor);
}

// The JSON encodes infinities as the strings "inf"/"-inf".
inline double json_number(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>() == "inf" ? INFINITY : -INFINITY;
  return v.get<double>();
}

}  // namespace rlrepro::stats::testing
