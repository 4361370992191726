#include "replay/prioritized_buffer.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rlrepro::replay {

PrioritizedReplayBuffer::PrioritizedReplayBuffer(int obs_dim, int action_dim, size_t capacity, PerConfig config)
    : config_(config), storage_(obs_dim, action_dim, capacity), tree_(capacity) {
  validate(config_);
}

size_t PrioritizedReplayBuffer::add(const Eigen::Ref<const Eigen::VectorXd>& obs,
                                    const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
                                    const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated) {
  const size_t slot = storage_.add(obs, action, reward, next_obs, terminated);
  tree_.set(slot, max_priority_);
  return slot;
}

void PrioritizedReplayBuffer::sample(int batch, int64_t env_step, Rng& rng, ReplayBatch& out) {
  if (storage_.size() == 0) fail("PrioritizedReplayBuffer: cannot sample from an empty buffer");
  if (batch <= 0 || batch > out.max_batch())
    fail("PrioritizedReplayBuffer: batch of ", batch, " outside the batch matrices' 1..", out.max_batch());
  if (weight_scratch_.size() < static_cast<size_t>(out.max_batch())) weight_scratch_.resize(out.max_batch());
  const double segment = tree_.total() / batch;
  for (int b = 0; b < batch; ++b) {
    const double u = segment * (b + rng.uniform());
    out.indices[b] = tree_.find_prefix(u);
  }
  const std::span<const size_t> slots(out.indices.data(), static_cast<size_t>(batch));
  storage_.gather(slots, out);
  const std::span<double> w(weight_scratch_.data(), static_cast<size_t>(batch));
  importance_weights(tree_, slots, per_beta(env_step, config_), w);
  for (int b = 0; b < batch; ++b) out.weight(b) = static_cast<float>(w[b]);
}

void PrioritizedReplayBuffer::update_priorities(std::span<const size_t> slots, std::span<const double> td_errors) {
  if (slots.size() != td_errors.size())
    fail("PrioritizedReplayBuffer::update_priorities: ", slots.size(), " slots but ", td_errors.size(), " TD errors");
  for (size_t k = 0; k < slots.size(); ++k) {
    if (slots[k] >= storage_.size())
      fail("PrioritizedReplayBuffer::update_priorities: slot ", slots[k], " is not filled (size ", storage_.size(), ")");
    const double p = per_priority(td_errors[k], config_);
    tree_.set(slots[k], p);
    max_priority_ = std::max(max_priority_, p);
  }
}

void PrioritizedReplayBuffer::save(ArchiveWriter& w, const std::string& prefix) const {
  storage_.save(w, prefix);
  w.put_f64(prefix + ".max_priority", max_priority_);
  std::vector<double> leaves(storage_.size());
  for (size_t i = 0; i < leaves.size(); ++i) leaves[i] = tree_.get(i);
  w.put_array<double>(prefix + ".priorities", leaves.data(), {static_cast<int64_t>(leaves.size())});
}

void PrioritizedReplayBuffer::load(const ArchiveReader& r, const std::string& prefix) {
  ReplayBuffer storage(storage_.obs_dim(), storage_.action_dim(), storage_.capacity());
  storage.load(r, prefix);
  std::vector<double> leaves(storage.size());
  r.get_array<double>(prefix + ".priorities", leaves.data(), {static_cast<int64_t>(leaves.size())});
  // Each internal node is recomputed as left + right, so setting the same leaves in any order
  // rebuilds the tree bit for bit.
  SumTree tree(storage.capacity());
  for (size_t i = 0; i < leaves.size(); ++i) tree.set(i, leaves[i]);
  max_priority_ = r.get_f64(prefix + ".max_priority");
  storage_ = std::move(storage);
  tree_ = std::move(tree);
}

}  // namespace rlrepro::replay
