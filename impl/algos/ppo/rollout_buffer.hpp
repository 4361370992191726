#pragma once
// PPO's on-policy rollout: n_steps transitions collected with one policy, then advantages and
// lambda-returns by compute_gae (algos/gae.hpp, the function the analytic GAE check verifies).
// Batch in columns (obs: obs_dim x n, actions: action_rows x n); per-step quantities are vectors
// so they pass to compute_gae as spans. next_values[t] is V(s'_t) where s'_t is not the next
// stored observation: V(true final observation) at a truncation, V(next observation) after the
// last step; finish() fills the others (values[t+1]) before GAE. Fixed capacity: nothing allocates
// after construction.
#include <cstdint>
#include <string>

#include "core/archive.hpp"
#include "nn/types.hpp"

namespace rlrepro::algos {

template <typename T>
class RolloutBuffer {
 public:
  RolloutBuffer() = default;
  RolloutBuffer(int capacity, int obs_dim, int action_rows);

  int capacity() const { return static_cast<int>(rewards.size()); }
  int size() const { return size_; }
  bool full() const { return size_ == capacity(); }
  void clear() { size_ = 0; }

  // next_value: V(s'_t) when the step was truncated (or is the last of the rollout and not
  // terminated); ignored otherwise.
  void add(const Eigen::Ref<const nn::Vec<T>>& obs, const Eigen::Ref<const nn::Vec<T>>& action, T logp, T value,
           T reward, bool terminated, bool truncated, T next_value);
  // Sets next_value of the last step (the bootstrap of a rollout cut mid-episode).
  void set_last_next_value(T v) { next_values[size_ - 1] = v; }
  // Completes next_values inside episodes and runs compute_gae. Requires a full buffer.
  void finish(T gamma, T lambda);

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

  nn::Mat<T> obs, actions;
  nn::Vec<T> logp, values, rewards, next_values, advantages, returns;
  Eigen::Matrix<uint8_t, Eigen::Dynamic, 1> terminated, truncated;

 private:
  int size_ = 0;
};

extern template class RolloutBuffer<float>;
extern template class RolloutBuffer<double>;

}  // namespace rlrepro::algos
