#include "replay/replay_buffer.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rlrepro::replay {

ReplayBatch::ReplayBatch(int obs_dim, int action_dim, int max_batch)
    : obs(FloatMat::Zero(obs_dim, max_batch)),
      action(FloatMat::Zero(action_dim, max_batch)),
      next_obs(FloatMat::Zero(obs_dim, max_batch)),
      reward(FloatRow::Zero(max_batch)),
      terminated(FloatRow::Zero(max_batch)),
      weight(FloatRow::Ones(max_batch)),
      indices(static_cast<size_t>(max_batch), 0) {
  if (obs_dim <= 0 || action_dim <= 0 || max_batch <= 0)
    fail("ReplayBatch: obs_dim, action_dim and max_batch must be positive, got ", obs_dim, ", ", action_dim, ", ",
         max_batch);
}

ReplayBuffer::ReplayBuffer(int obs_dim, int action_dim, size_t capacity)
    : obs_dim_(obs_dim), action_dim_(action_dim), capacity_(capacity) {
  if (obs_dim <= 0) fail("ReplayBuffer: obs_dim must be positive, got ", obs_dim);
  if (action_dim <= 0) fail("ReplayBuffer: action_dim must be positive, got ", action_dim);
  if (capacity == 0) fail("ReplayBuffer: capacity must be positive");
  // for_overwrite: no value-initialisation, so untouched pages are never committed.
  obs_ = std::make_unique_for_overwrite<float[]>(capacity * obs_dim);
  next_obs_ = std::make_unique_for_overwrite<float[]>(capacity * obs_dim);
  act_ = std::make_unique_for_overwrite<float[]>(capacity * action_dim);
  rew_ = std::make_unique_for_overwrite<float[]>(capacity);
  term_ = std::make_unique_for_overwrite<uint8_t[]>(capacity);
}

size_t ReplayBuffer::add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
                         double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated) {
  if (obs.size() != obs_dim_) fail("ReplayBuffer::add: obs has ", obs.size(), " entries, the buffer stores ", obs_dim_);
  if (next_obs.size() != obs_dim_)
    fail("ReplayBuffer::add: next_obs has ", next_obs.size(), " entries, the buffer stores ", obs_dim_);
  if (action.size() != action_dim_)
    fail("ReplayBuffer::add: action has ", action.size(), " entries, the buffer stores ", action_dim_);
  const size_t slot = next_;
  float* o = obs_.get() + slot * obs_dim_;
  float* n = next_obs_.get() + slot * obs_dim_;
  float* a = act_.get() + slot * action_dim_;
  for (int i = 0; i < obs_dim_; ++i) {
    o[i] = static_cast<float>(obs[i]);
    n[i] = static_cast<float>(next_obs[i]);
  }
  for (int i = 0; i < action_dim_; ++i) a[i] = static_cast<float>(action[i]);
  rew_[slot] = static_cast<float>(reward);
  term_[slot] = terminated ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  return slot;
}

// A slot's vectors are a few floats each (3 and 1 for Pendulum); gather() is compiled without GCC's
// loop-to-memcpy rewrite, since a memcpy call per vector costs more than copying them in place.
namespace {
[[gnu::always_inline]] inline void copy_floats(const float* src, int n, float* dst) {
  for (int i = 0; i < n; ++i) dst[i] = src[i];
}
}  // namespace

__attribute__((optimize("no-tree-loop-distribute-patterns"))) void ReplayBuffer::gather(std::span<const size_t> slots,
                                                                                         ReplayBatch& out) const {
  const int batch = static_cast<int>(slots.size());
  if (batch <= 0 || batch > out.max_batch())
    fail("ReplayBuffer: batch of ", batch, " outside the batch matrices' 1..", out.max_batch());
  if (out.obs.rows() != obs_dim_ || out.action.rows() != action_dim_)
    fail("ReplayBuffer: batch matrices are for obs_dim ", out.obs.rows(), " / action_dim ", out.action.rows(),
         ", the buffer stores ", obs_dim_, " / ", action_dim_);
  for (int b = 0; b < batch; ++b) {
    const size_t s = slots[b];
    if (s >= size_) fail("ReplayBuffer: slot ", s, " is not filled (size ", size_, ")");
    copy_floats(obs_.get() + s * obs_dim_, obs_dim_, out.obs.col(b).data());
    copy_floats(next_obs_.get() + s * obs_dim_, obs_dim_, out.next_obs.col(b).data());
    copy_floats(act_.get() + s * action_dim_, action_dim_, out.action.col(b).data());
    out.reward(b) = rew_[s];
    out.terminated(b) = term_[s] ? 1.0f : 0.0f;
    if (&out.indices[0] + b != &slots[b]) out.indices[b] = s;
  }
  out.batch = batch;
}

void ReplayBuffer::sample(int batch, Rng& rng, ReplayBatch& out) const {
  if (size_ == 0) fail("ReplayBuffer: cannot sample from an empty buffer");
  if (batch <= 0 || batch > out.max_batch())
    fail("ReplayBuffer: batch of ", batch, " outside the batch matrices' 1..", out.max_batch());
  for (int b = 0; b < batch; ++b) out.indices[b] = static_cast<size_t>(rng.uniform_int(size_));
  gather(std::span<const size_t>(out.indices.data(), static_cast<size_t>(batch)), out);
  out.weight.head(batch).setOnes();
}

void ReplayBuffer::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put_u64(prefix + ".capacity", capacity_);
  w.put_i64(prefix + ".obs_dim", obs_dim_);
  w.put_i64(prefix + ".action_dim", action_dim_);
  w.put_u64(prefix + ".size", size_);
  w.put_u64(prefix + ".next", next_);
  const int64_t n = static_cast<int64_t>(size_);
  w.put_array<float>(prefix + ".obs", obs_.get(), {n, obs_dim_});
  w.put_array<float>(prefix + ".next_obs", next_obs_.get(), {n, obs_dim_});
  w.put_array<float>(prefix + ".action", act_.get(), {n, action_dim_});
  w.put_array<float>(prefix + ".reward", rew_.get(), {n});
  w.put_array<uint8_t>(prefix + ".terminated", term_.get(), {n});
}

void ReplayBuffer::load(const ArchiveReader& r, const std::string& prefix) {
  const auto expect = [&](const std::string& key, uint64_t got, uint64_t want) {
    if (got != want)
      fail(r.source_name(), ": entry '", prefix, ".", key, "' is ", got, ", this replay buffer has ", want);
  };
  expect("capacity", r.get_u64(prefix + ".capacity"), capacity_);
  expect("obs_dim", static_cast<uint64_t>(r.get_i64(prefix + ".obs_dim")), static_cast<uint64_t>(obs_dim_));
  expect("action_dim", static_cast<uint64_t>(r.get_i64(prefix + ".action_dim")), static_cast<uint64_t>(action_dim_));
  const uint64_t size = r.get_u64(prefix + ".size");
  const uint64_t next = r.get_u64(prefix + ".next");
  if (size > capacity_ || next >= capacity_ || (size < capacity_ && next != size))
    fail(r.source_name(), ": entries '", prefix, ".size' = ", size, " and '", prefix, ".next' = ", next,
         " are inconsistent for capacity ", capacity_);
  const int64_t n = static_cast<int64_t>(size);
  r.get_array<float>(prefix + ".obs", obs_.get(), {n, obs_dim_});
  r.get_array<float>(prefix + ".next_obs", next_obs_.get(), {n, obs_dim_});
  r.get_array<float>(prefix + ".action", act_.get(), {n, action_dim_});
  r.get_array<float>(prefix + ".reward", rew_.get(), {n});
  r.get_array<uint8_t>(prefix + ".terminated", term_.get(), {n});
  size_ = size;
  next_ = next;
}

}  // namespace rlrepro::replay
