#pragma once
// Prioritized experience replay as the D3QN/SAC course project states it (its eqs. 23-25, after
// Schaul et al. 2016), over a uniform ReplayBuffer's storage:
//   - the priority of a transition is p_i = |TD error| (SAC: the mean over the two critics, eq. 23);
//     the sum-tree stores (p_i + epsilon)^alpha (alpha 0.6, the paper's beta_1), so P(i) is eq. 24;
//   - a new transition enters at the largest priority seen so far (1 before any update), so each
//     is replayed at least once with high probability (Schaul et al., Algorithm 1 line 6);
//   - importance weights w_i = (N P(i))^-beta / max_j w_j (eq. 25 normalised by the max over the
//     buffer), beta = 0.4 rising 0.001 per env step up to 1.0 (the paper's beta_2);
//   - sampling is stratified: the total is cut into `batch` equal segments and one prefix sum is
//     drawn uniformly in each (Schaul et al., Sec. 3.3), so a batch spreads over the distribution.
#include <cstdint>
#include <span>
#include <string>

#include "replay/per_weights.hpp"
#include "replay/replay_buffer.hpp"
#include "replay/sum_tree.hpp"

namespace rlrepro::replay {

class PrioritizedReplayBuffer {
 public:
  PrioritizedReplayBuffer(int obs_dim, int action_dim, size_t capacity, PerConfig config = {});

  const PerConfig& config() const { return config_; }
  const ReplayBuffer& storage() const { return storage_; }
  const SumTree& tree() const { return tree_; }
  size_t size() const { return storage_.size(); }
  size_t capacity() const { return storage_.capacity(); }
  // Largest tree priority ((|delta| + eps)^alpha) assigned so far; new transitions get it.
  double max_priority() const { return max_priority_; }

  size_t add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
             double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated);

  // Stratified proportional sample of `batch` slots, importance weights for beta(env_step) into
  // out.weight. No allocation.
  void sample(int batch, int64_t env_step, Rng& rng, ReplayBatch& out);
  // Sets the priority of each slot from its TD error magnitude (per_priority). No allocation.
  void update_priorities(std::span<const size_t> slots, std::span<const double> td_errors);

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  PerConfig config_;
  ReplayBuffer storage_;
  SumTree tree_;
  double max_priority_ = 1.0;
  std::vector<double> weight_scratch_;
};

}  // namespace rlrepro::replay
