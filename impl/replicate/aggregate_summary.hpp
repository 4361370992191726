#pragma once
// rliable-style summaries of a paper at a budget (Agarwal et al. 2021, "Deep RL at the Edge of the
// Statistical Precipice"): for each grid block with at least two tasks that have a random-policy
// return ([normalization]) and at least two groups, the final returns normalised per task as
// (x - random) / (best - random), where best is the highest group mean on that task among the
// block's groups at this budget; then per group the interquartile mean and the mean over tasks with
// 95% stratified-bootstrap intervals (50,000 resamples), the performance profile (fraction of runs
// above each tau, 2,000 resamples), and the probability of improvement for the pairs of the paper's
// compare claims on final_return inside the block. Seeded (0), so a rerun gives the same numbers.
#include <string>

#include <vector>

#include "replicate/claim_evaluation.hpp"
#include "replicate/claims_document.hpp"
#include "replicate/reference.hpp"

namespace rlrepro::replicate {

// claims.json's "aggregates" (empty when the paper has no [normalization]).
std::vector<AggregateBlock> aggregate_summary(const Reference& ref, const std::string& budget, const SampleSource& samples,
                                 int interval_resamples = 50000, int profile_resamples = 2000);

}  // namespace rlrepro::replicate
