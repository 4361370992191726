#pragma once
// Uniform experience replay: a ring buffer of (obs, action, reward, next_obs, terminated).
//
// Storage is float32 (the networks' type): observations and actions arrive as float64 from the env
// and are rounded once on insert, so a sampled batch is exactly what the networks would have seen
// from a float conversion at update time. next_obs is stored separately (not as an index into the
// next slot) so episode boundaries and time-limit truncations need no bookkeeping; at 1e6 slots and
// 17/6 dims that is 168 MB. Memory is allocated for the full capacity up front but left
// uninitialised, so the operating system commits pages only as slots are filled.
//
// Only `terminated` is stored: a truncated step bootstraps from next_obs like any other step.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>

#include "core/archive.hpp"
#include "core/rng.hpp"

namespace rlrepro::replay {

using FloatMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using FloatRow = Eigen::Matrix<float, 1, Eigen::Dynamic>;

// A sampled minibatch in caller-owned matrices, batch in columns. Sized once for max_batch; a
// sample of B <= max_batch fills the first B columns (and indices[0..B)).
struct ReplayBatch {
  FloatMat obs, action, next_obs;  // dim x max_batch
  FloatRow reward, terminated;     // 1 x max_batch; terminated is 0 or 1
  FloatRow weight;                 // importance weights (1 for uniform replay)
  std::vector<size_t> indices;     // slot of each column (for priority refreshes)
  int batch = 0;                   // columns filled by the last sample

  ReplayBatch() = default;
  ReplayBatch(int obs_dim, int action_dim, int max_batch);
  int max_batch() const { return static_cast<int>(obs.cols()); }
};

class ReplayBuffer {
 public:
  ReplayBuffer(int obs_dim, int action_dim, size_t capacity);

  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }
  size_t capacity() const { return capacity_; }
  size_t size() const { return size_; }
  size_t next_slot() const { return next_; }  // where the next add() writes

  // Copies (rounding to float32) into the next slot, overwriting the oldest when full. Returns the
  // slot written. Errors name the mismatching dimension.
  size_t add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
             double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated);

  // batch slots drawn uniformly with replacement (rng.uniform_int(size)) into out; weights set to 1.
  // No allocation.
  void sample(int batch, Rng& rng, ReplayBatch& out) const;
  // Copies the given slots into out's columns 0..slots.size(). No allocation.
  void gather(std::span<const size_t> slots, ReplayBatch& out) const;

  // Views of one slot (for tests and inspection).
  Eigen::Map<const Eigen::VectorXf> obs(size_t slot) const { return {obs_.get() + slot * obs_dim_, obs_dim_}; }
  Eigen::Map<const Eigen::VectorXf> action(size_t slot) const { return {act_.get() + slot * action_dim_, action_dim_}; }
  Eigen::Map<const Eigen::VectorXf> next_obs(size_t slot) const { return {next_obs_.get() + slot * obs_dim_, obs_dim_}; }
  float reward(size_t slot) const { return rew_[slot]; }
  bool terminated(size_t slot) const { return term_[slot] != 0; }

  // The whole buffer (the used slots, the write position, the dimensions) under "<prefix>.*".
  void save(ArchiveWriter& w, const std::string& prefix) const;
  // Checks capacity and dimensions against this buffer, naming the entry that differs.
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  int obs_dim_, action_dim_;
  size_t capacity_;
  size_t size_ = 0, next_ = 0;
  std::unique_ptr<float[]> obs_, act_, next_obs_, rew_;
  std::unique_ptr<uint8_t[]> term_;
};

}  // namespace rlrepro::replay
