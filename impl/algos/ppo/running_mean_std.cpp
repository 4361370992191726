#include "algos/ppo/running_mean_std.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

RunningMeanStd::RunningMeanStd(int dim, double prior_count)
    : mean_(Eigen::VectorXd::Zero(dim)), var_(Eigen::VectorXd::Ones(dim)), delta_(Eigen::VectorXd::Zero(dim)),
      count_(prior_count) {
  if (dim <= 0) fail("RunningMeanStd: dimension must be positive, got ", dim);
  if (!(prior_count >= 0)) fail("RunningMeanStd: prior_count must be >= 0, got ", prior_count);
}

void RunningMeanStd::update_from_moments(const Eigen::Ref<const Eigen::VectorXd>& batch_mean,
                                         const Eigen::Ref<const Eigen::VectorXd>& batch_var, double batch_count) {
  if (batch_mean.size() != mean_.size() || batch_var.size() != mean_.size())
    fail("RunningMeanStd: batch has ", batch_mean.size(), " coordinates, expected ", mean_.size());
  if (!(batch_count > 0)) return;
  const double total = count_ + batch_count;
  for (Eigen::Index i = 0; i < mean_.size(); ++i) {
    const double delta = batch_mean[i] - mean_[i];
    const double m2 = var_[i] * count_ + batch_var[i] * batch_count + delta * delta * count_ * batch_count / total;
    mean_[i] += delta * batch_count / total;
    var_[i] = m2 / total;
  }
  count_ = total;
}

void RunningMeanStd::update(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != mean_.size()) fail("RunningMeanStd: sample has ", x.size(), " coordinates, expected ", mean_.size());
  delta_.setZero();  // the variance of a batch of one
  update_from_moments(x, delta_, 1.0);
}

void RunningMeanStd::merge(const RunningMeanStd& other) { update_from_moments(other.mean_, other.var_, other.count_); }

void RunningMeanStd::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put_array(prefix + ".mean", mean_.data(), {static_cast<int64_t>(mean_.size())});
  w.put_array(prefix + ".var", var_.data(), {static_cast<int64_t>(var_.size())});
  w.put_f64(prefix + ".count", count_);
}

void RunningMeanStd::load(const ArchiveReader& r, const std::string& prefix) {
  r.get_array(prefix + ".mean", mean_.data(), {static_cast<int64_t>(mean_.size())});
  r.get_array(prefix + ".var", var_.data(), {static_cast<int64_t>(var_.size())});
  count_ = r.get_f64(prefix + ".count");
}

namespace {
template <typename Out>
void normalize_into(const RunningMeanStd& stats, double epsilon, double clip, const Eigen::VectorXd& x, Out& out) {
  if (x.size() != stats.dim() || out.size() != stats.dim())
    fail("normalize_observation: observation has ", x.size(), " entries, expected ", stats.dim());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double z = (x[i] - stats.mean()[i]) / std::sqrt(stats.var()[i] + epsilon);
    out[i] = static_cast<typename Out::Scalar>(std::clamp(z, -clip, clip));
  }
}
}  // namespace

void normalize_observation(const RunningMeanStd& stats, double epsilon, double clip, const Eigen::VectorXd& x,
                           Eigen::Ref<Eigen::VectorXf> out) {
  normalize_into(stats, epsilon, clip, x, out);
}
void normalize_observation(const RunningMeanStd& stats, double epsilon, double clip, const Eigen::VectorXd& x,
                           Eigen::Ref<Eigen::VectorXd> out) {
  normalize_into(stats, epsilon, clip, x, out);
}

double RewardScaler::scale(double reward, bool episode_end) {
  ret_ = ret_ * gamma_ + reward;
  one_[0] = ret_;
  stats_.update(one_);
  const double scaled = std::clamp(reward / std::sqrt(stats_.var()[0] + epsilon_), -clip_, clip_);
  if (episode_end) ret_ = 0;
  return scaled;
}

void RewardScaler::save(ArchiveWriter& w, const std::string& prefix) const {
  stats_.save(w, prefix + ".stats");
  w.put_f64(prefix + ".return", ret_);
}

void RewardScaler::load(const ArchiveReader& r, const std::string& prefix) {
  stats_.load(r, prefix + ".stats");
  ret_ = r.get_f64(prefix + ".return");
}

}  // namespace rlrepro::algos
