#pragma once
// The report's "Aggregate performance across tasks" section: claims.json's "aggregates"
// (aggregate_summary.hpp) as tables, with the normalisation stated. Descriptive: it decides no
// claim (the claims are decided per task, as the papers state them).
#include <string>

#include "replicate/claims_document.hpp"

namespace rlrepro::replicate {

std::string aggregate_section(const ClaimsDocument& claims);

}  // namespace rlrepro::replicate
