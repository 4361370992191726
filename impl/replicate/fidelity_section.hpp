#pragma once
// A paper report's "Baseline fidelity" section: for every group of the paper, the verdicts of the
// `baselines` target's rows on the same algorithm (reference/baselines.toml: our implementation,
// run with a published source's protocol, against that source's curve), so a reader of "X beats
// SAC" sees whether our SAC learns like the implementations the field trusts.
#include <string>

#include <optional>

#include "replicate/claims_document.hpp"
#include "replicate/reference.hpp"

namespace rlrepro::replicate {

// `baselines` is the baselines target's claims.json (null when there is none); `source` says which
// results file it is (or where none was found).
std::string fidelity_section(const Reference& paper, const std::optional<ClaimsDocument>& baselines, const std::string& source);

}  // namespace rlrepro::replicate
