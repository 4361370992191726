#pragma once
// Holm–Bonferroni step-down adjustment of m p-values (one paper's claims): with p sorted ascending,
// adjusted p_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)), returned in the input order. Rejecting
// where adjusted p < alpha controls the family-wise error rate at alpha.
#include <span>
#include <vector>

namespace rlrepro::stats {

std::vector<double> holm_adjust(std::span<const double> p_values);  // fails on values outside [0, 1]

}  // namespace rlrepro::stats
