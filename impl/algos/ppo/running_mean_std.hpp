#pragma once
// Running mean and variance per coordinate, merged batch by batch with the parallel formula of
// Chan, Golub & LeVeque (1979), exactly as Stable-Baselines3's RunningMeanStd (and Baselines'):
//   delta = mean_b - mean,  n = count + count_b,
//   mean += delta * count_b / n,
//   var   = (var * count + var_b * count_b + delta^2 * count * count_b / n) / n   (population variance)
// The statistics start at mean 0, var 1, count prior_count (SB3: 1e-4), i.e. a pseudo-batch that
// keeps the first normalisation finite. Everything is double: the counts reach millions.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/archive.hpp"

namespace rlrepro::algos {

class RunningMeanStd {
 public:
  RunningMeanStd() = default;
  explicit RunningMeanStd(int dim, double prior_count = 1e-4);

  int dim() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& var() const { return var_; }
  double count() const { return count_; }

  // One sample (a batch of one: its variance is 0). No allocation.
  void update(const Eigen::Ref<const Eigen::VectorXd>& x);
  // A batch given by its moments (population variance).
  void update_from_moments(const Eigen::Ref<const Eigen::VectorXd>& batch_mean,
                           const Eigen::Ref<const Eigen::VectorXd>& batch_var, double batch_count);
  // Merges another accumulator's statistics into this one (the same formula).
  void merge(const RunningMeanStd& other);

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);  // checks the dimension

 private:
  Eigen::VectorXd mean_, var_, delta_;
  double count_ = 0;
};

// VecNormalize's observation transform: clip((x - mean) / sqrt(var + eps), -clip, clip).
void normalize_observation(const RunningMeanStd& stats, double epsilon, double clip, const Eigen::VectorXd& x,
                           Eigen::Ref<Eigen::VectorXf> out);
void normalize_observation(const RunningMeanStd& stats, double epsilon, double clip, const Eigen::VectorXd& x,
                           Eigen::Ref<Eigen::VectorXd> out);

// VecNormalize's reward scaling: a running discounted return R <- gamma R + r feeds a scalar
// RunningMeanStd, and each reward is divided by that return's std: clip(r / sqrt(var + eps), +-clip).
// R restarts at 0 after every episode end (terminated or truncated).
class RewardScaler {
 public:
  RewardScaler() = default;
  RewardScaler(double gamma, double epsilon, double clip) : gamma_(gamma), epsilon_(epsilon), clip_(clip), stats_(1) {}
  // Updates the statistics with this reward and returns it scaled.
  double scale(double reward, bool episode_end);
  const RunningMeanStd& stats() const { return stats_; }
  double running_return() const { return ret_; }
  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  double gamma_ = 0.99, epsilon_ = 1e-8, clip_ = 10.0;
  RunningMeanStd stats_;
  double ret_ = 0;
  Eigen::VectorXd one_ = Eigen::VectorXd::Zero(1);
};

}  // namespace rlrepro::algos
