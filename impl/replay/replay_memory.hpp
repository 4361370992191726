#pragma once
// The replay an off-policy agent shell samples from, uniform or prioritized behind one interface, so
// the shell (algos/common/replay_agent.hpp) has no branch on which. The two buffers stay concrete
// classes for the agents that only ever use one (DQN, DDPG/TD3 call ReplayBuffer directly).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "replay/per_weights.hpp"
#include "replay/replay_buffer.hpp"

namespace rlrepro::replay {

class ReplayMemory {
 public:
  virtual ~ReplayMemory() = default;
  virtual size_t size() const = 0;
  virtual void add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
                   double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated) = 0;
  // `batch` slots into out (out.weight: importance weights at env_step, or 1 for uniform). No allocation.
  virtual void sample(int batch, int64_t env_step, Rng& rng, ReplayBatch& out) = 0;
  // The TD errors of the batch just sampled (slot by slot). Uniform replay keeps no priorities and
  // ignores them; prioritized replay requires one error per slot.
  virtual void update_priorities(std::span<const size_t> slots, std::span<const double> td_errors) = 0;
  virtual void save(ArchiveWriter& w, const std::string& prefix) const = 0;
  virtual void load(const ArchiveReader& r, const std::string& prefix) = 0;
};

std::unique_ptr<ReplayMemory> make_uniform_memory(int obs_dim, int action_dim, size_t capacity);
// Errors in config (validate) are thrown as they are, for the caller to name its settings.
std::unique_ptr<ReplayMemory> make_prioritized_memory(int obs_dim, int action_dim, size_t capacity, PerConfig config);

}  // namespace rlrepro::replay
