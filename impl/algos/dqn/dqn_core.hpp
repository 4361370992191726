#pragma once
// One minibatch update of the DQN family, templated on the scalar so tests run it in double.
//   target   y_b = r_b + gamma (1 - terminated_b) Q_target(s'_b, a*_b)
//            a*_b = argmax_a Q_target(s'_b, a)   (DQN, Mnih et al. 2015: the max of the target net)
//            a*_b = argmax_a Q_online(s'_b, a)   (Double DQN, van Hasselt et al. 2016: chosen online,
//                                                 valued by the target net)
//            Truncated steps are stored as not terminated, so they bootstrap from s'.
//            Ties in argmax go to the lowest action index.
//   loss     L = mean_b smoothL1(Q_online(s_b, a_b) - y_b)   (torch smooth_l1_loss, mean)
//            y is a constant (no gradient into the target net; through the online net's argmax
//            none flows either, as argmax is piecewise constant).
//   step     optional global-norm clip, then Adam or RMSprop on the online parameters.
// The target net is copied from the online net by sync_target() (the hard update every C steps).
#include <memory>
#include <string>

#include "algos/dqn/q_network.hpp"
#include "core/archive.hpp"
#include "nn/types.hpp"
#include "optim/optimizer.hpp"

namespace rlrepro::algos {

struct DqnSettings;

template <typename T>
struct DqnBatch {
  nn::ConstMatRef<T> obs, action, next_obs;           // obs: dim x B; action: 1 x B (the index)
  nn::ConstWeightsRef<T> reward, terminated;          // 1 x B; terminated is 0 or 1
};

struct DqnUpdateStats {
  double loss = 0;
  double q_mean = 0;       // mean over the batch of Q_online(s, a)
  double target_mean = 0;  // mean of y
  double grad_norm = 0;    // global gradient norm before clipping
};

template <typename T>
class DqnCore {
 public:
  DqnCore(const DqnSettings& s, const QNetworkSpec& net, int max_batch, Rng& init_rng);

  QNetwork<T>& online() { return online_; }
  const QNetwork<T>& online() const { return online_; }
  QNetwork<T>& target() { return target_; }
  const QNetwork<T>& target() const { return target_; }
  int max_batch() const { return max_batch_; }

  // y into targets() (first B entries). No allocation.
  void compute_targets(const DqnBatch<T>& b);
  const nn::Mat<T>& targets() const { return y_; }  // 1 x max_batch
  // The loss of the batch; online().net().grads() hold its gradient afterwards (zeroed first).
  double loss_and_gradient(const DqnBatch<T>& b, DqnUpdateStats* stats = nullptr);
  // loss_and_gradient, clip, optimiser step. Throws DivergenceError on a non-finite loss or
  // parameter. No allocation.
  void update(const DqnBatch<T>& b, DqnUpdateStats& stats);
  void sync_target();
  int64_t updates() const { return updates_; }

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  bool double_q_;
  double gamma_, beta_, max_grad_norm_;
  int max_batch_;
  QNetwork<T> online_, target_;
  std::unique_ptr<optim::Optimizer<T>> optimizer_;
  typename QNetwork<T>::Pass pass_, next_online_pass_, next_target_pass_;
  nn::Mat<T> y_, pred_, dpred_;  // 1 x max_batch
  nn::Mat<T> dq_;
  int64_t updates_ = 0;
};

extern template class DqnCore<float>;
extern template class DqnCore<double>;

}  // namespace rlrepro::algos
