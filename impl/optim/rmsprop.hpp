#pragma once
// RMSprop with torch.optim.RMSprop's semantics (PyTorch 2.x):
//   g <- g + weight_decay * p
//   v <- alpha v + (1 - alpha) g^2                              (square_avg)
//   centered:  a <- lerp(a, g, 1 - alpha);  d = sqrt(v - a^2) + eps    (grad_avg)
//   otherwise: d = sqrt(v) + eps                                 (eps outside the sqrt)
//   momentum > 0: b <- momentum b + g / d;  p <- p - lr b        (momentum_buffer)
//   otherwise:    p <- p - lr g / d
// One deliberate difference: where rounding makes v - a^2 negative (a gradient that is constant to
// the last bit), torch takes sqrt of a negative number and the parameter becomes NaN; we clamp to 0.
//
// The MinAtar DQN (Young & Tian 2019) maps DeepMind's RMSProp settings (step size 2.5e-4, squared
// gradient momentum 0.95, min squared gradient 0.01) onto torch like this, in kenjyoung/MinAtar
// examples/dqn.py:
//   optim.RMSprop(policy_net.parameters(), lr=step_size, alpha=SQUARED_GRAD_MOMENTUM, centered=True,
//                 eps=MIN_SQUARED_GRAD, momentum=GRAD_MOMENTUM)   with GRAD_MOMENTUM = 0.95
// (commit 3f078e51); an earlier version of the same file (commit 46b00d9d) has no GRAD_MOMENTUM and
// omits momentum. Note that torch adds eps outside the sqrt, whereas DeepMind's "min squared
// gradient" sat inside it; MinAtar's numbers are torch's semantics, and so are ours.
#include "optim/optimizer.hpp"

namespace rlrepro::optim {

struct RmspropConfig {
  double lr = 1e-2;
  double alpha = 0.99;
  double eps = 1e-8;
  double weight_decay = 0.0;
  double momentum = 0.0;
  bool centered = false;
};

// The MinAtar DQN's optimiser (see above); with_momentum=false gives the earlier dqn.py's.
RmspropConfig minatar_dqn_rmsprop(bool with_momentum = true);

void validate(const RmspropConfig& c, const std::string& owner = "RMSprop");

template <typename T>
class Rmsprop final : public Optimizer<T> {
 public:
  explicit Rmsprop(Eigen::Index size, RmspropConfig config = {});

  void step(VectorRef<T> params, const ConstVectorRef<T>& grads) override;

  Eigen::Index size() const override { return square_avg_.size(); }
  int64_t steps_taken() const override { return step_; }
  double learning_rate() const override { return config_.lr; }
  void set_learning_rate(double lr) override;
  const RmspropConfig& config() const { return config_; }
  const Vector<T>& square_avg() const { return square_avg_; }
  const Vector<T>& grad_avg() const { return grad_avg_; }                // zeros unless centered
  const Vector<T>& momentum_buffer() const { return momentum_buffer_; }  // zeros unless momentum > 0

  void save(ArchiveWriter& out, const std::string& prefix) const override;
  void load(const ArchiveReader& in, const std::string& prefix) override;

 private:
  RmspropConfig config_;
  int64_t step_ = 0;
  Vector<T> square_avg_;
  // Allocated whatever the config, so load() may switch centered/momentum without reallocating.
  Vector<T> grad_avg_;
  Vector<T> momentum_buffer_;
};

extern template class Rmsprop<float>;
extern template class Rmsprop<double>;

}  // namespace rlrepro::optim
