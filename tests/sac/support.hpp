#pragma once
// Shared by the SAC tests: the suite's central differences (tests/support/gradcheck.hpp) and tiny
// double-precision batches.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "algos/sac/sac_core.hpp"
#include "tests/support/gradcheck.hpp"

namespace rlrepro::algos::testing {

using rlrepro::testing::expect_gradients_close;
using rlrepro::testing::numeric_gradient;

// Unit PER weights: the weighted losses reduce to plain means over the batch.
struct TinyBatch : rlrepro::testing::RandomTransitions {
  Eigen::RowVectorXd weight;
  SacBatch<double> view() const { return {obs, action, next_obs, reward, terminated, weight}; }
};

inline TinyBatch tiny_batch(int obs_dim, int act_dim, int B, uint64_t seed) {
  return {rlrepro::testing::random_transitions(obs_dim, act_dim, B, seed), Eigen::RowVectorXd::Ones(B)};
}

inline SacSettings tiny_settings(SacVariant variant = SacVariant::V2) {
  SacSettings s;
  s.variant = variant;
  s.hidden = {5, 4};
  s.batch_size = 6;
  return s;
}

}  // namespace rlrepro::algos::testing
