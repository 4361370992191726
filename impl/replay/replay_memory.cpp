#include "replay/replay_memory.hpp"

#include "replay/prioritized_buffer.hpp"

namespace rlrepro::replay {

namespace {

class UniformMemory final : public ReplayMemory {
 public:
  UniformMemory(int obs_dim, int action_dim, size_t capacity) : buffer_(obs_dim, action_dim, capacity) {}
  size_t size() const override { return buffer_.size(); }
  void add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
           double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated) override {
    buffer_.add(obs, action, reward, next_obs, terminated);
  }
  void sample(int batch, int64_t /*env_step*/, Rng& rng, ReplayBatch& out) override { buffer_.sample(batch, rng, out); }
  void update_priorities(std::span<const size_t>, std::span<const double>) override {}
  void save(ArchiveWriter& w, const std::string& prefix) const override { buffer_.save(w, prefix); }
  void load(const ArchiveReader& r, const std::string& prefix) override { buffer_.load(r, prefix); }

 private:
  ReplayBuffer buffer_;
};

class PrioritizedMemory final : public ReplayMemory {
 public:
  PrioritizedMemory(int obs_dim, int action_dim, size_t capacity, PerConfig config)
      : buffer_(obs_dim, action_dim, capacity, config) {}
  size_t size() const override { return buffer_.size(); }
  void add(const Eigen::Ref<const Eigen::VectorXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& action,
           double reward, const Eigen::Ref<const Eigen::VectorXd>& next_obs, bool terminated) override {
    buffer_.add(obs, action, reward, next_obs, terminated);
  }
  void sample(int batch, int64_t env_step, Rng& rng, ReplayBatch& out) override {
    buffer_.sample(batch, env_step, rng, out);
  }
  void update_priorities(std::span<const size_t> slots, std::span<const double> td_errors) override {
    buffer_.update_priorities(slots, td_errors);
  }
  void save(ArchiveWriter& w, const std::string& prefix) const override { buffer_.save(w, prefix); }
  void load(const ArchiveReader& r, const std::string& prefix) override { buffer_.load(r, prefix); }

 private:
  PrioritizedReplayBuffer buffer_;
};

}  // namespace

std::unique_ptr<ReplayMemory> make_uniform_memory(int obs_dim, int action_dim, size_t capacity) {
  return std::make_unique<UniformMemory>(obs_dim, action_dim, capacity);
}

std::unique_ptr<ReplayMemory> make_prioritized_memory(int obs_dim, int action_dim, size_t capacity, PerConfig config) {
  return std::make_unique<PrioritizedMemory>(obs_dim, action_dim, capacity, config);
}

}  // namespace rlrepro::replay
