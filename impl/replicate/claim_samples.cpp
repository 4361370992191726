#include "replicate/claim_samples.hpp"

#include <algorithm>

namespace rlrepro::replicate {

std::vector<std::vector<double>> samples_in_claims(const ClaimsDocument& claims, size_t min_size) {
  std::vector<std::vector<double>> out;
  for (const auto& c : claims.claims)
    for (const auto& r : c.rows)
      for (const Measurement* side : r.sides()) {
        const std::vector<double>& v = side->samples;
        if (v.size() >= min_size && std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
      }
  return out;
}

}  // namespace rlrepro::replicate
