#pragma once
// Generalised advantage estimation (Schulman et al. 2016) over a rollout of T steps that may span
// several episodes. For step t: delta_t = r_t + gamma (1 - terminated_t) V(s'_t) - V(s_t), where s'_t
// is the observation step t produced (for a truncated step: the final observation before reset,
// whose value is bootstrapped because a time limit is not a terminal state). Then
//   A_t = delta_t + gamma lambda (1 - done_t) A_{t+1},  done_t = terminated_t or truncated_t,
// with A_T = 0 after the last step (its delta already bootstraps from next_values[T-1]), and
// returns_t = A_t + V(s_t) (the lambda-return, the value target PPO regresses on).
#include <cstdint>
#include <span>

namespace rlrepro::algos {

// All spans have the rollout length; next_values[t] = V(s'_t): values[t+1] inside an episode, V(final
// observation) at a truncation or at the end of the rollout, ignored at a termination.
// Throws Error on mismatched lengths or gamma/lambda outside [0, 1].
template <typename T>
void compute_gae(std::span<const T> rewards, std::span<const T> values, std::span<const T> next_values,
                 std::span<const uint8_t> terminated, std::span<const uint8_t> truncated, T gamma, T lambda,
                 std::span<T> advantages, std::span<T> returns);

}  // namespace rlrepro::algos
