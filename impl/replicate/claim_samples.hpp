#pragma once
// Every per-seed sample a claims.json carries (each row's groups: better/worse, first/second,
// sample), one per (group, env, metric) row side, for simulations that resample real returns
// (`rlrepro stats calibrate --sequential --pool`). Samples with fewer than `min_size` values are
// left out; a sample that appears in several rows is kept once.
#include <vector>

#include "replicate/claims_document.hpp"

namespace rlrepro::replicate {

std::vector<std::vector<double>> samples_in_claims(const ClaimsDocument& claims, size_t min_size = 5);

}  // namespace rlrepro::replicate
