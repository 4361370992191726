#pragma once
// Adam (Kingma & Ba 2015) with torch.optim.Adam's semantics (PyTorch 2.x, amsgrad=False):
//   g <- g + weight_decay * p                      (L2 penalty folded into the gradient, not AdamW)
//   m <- lerp(m, g, 1 - beta1)                     (= beta1 m + (1 - beta1) g)
//   v <- beta2 v + (1 - beta2) g^2
//   p <- p - lr / (1 - beta1^t) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)   (eps outside the sqrt)
// Bias corrections are computed in double from the step count t, as torch does in Python.
// The float square root is Eigen's fast one, not IEEE (adam.cpp says where and what that changes).
// weight_decay 1e-2 is the original DDPG critic's setting (Lillicrap et al. 2016, Sec. 7).
#include "optim/optimizer.hpp"

namespace rlrepro::optim {

struct AdamConfig {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
};

// Throws Error naming the field when a hyperparameter is outside the range torch accepts.
void validate(const AdamConfig& c, const std::string& owner = "Adam");

template <typename T>
class Adam final : public Optimizer<T> {
 public:
  explicit Adam(Eigen::Index size, AdamConfig config = {});

  void step(VectorRef<T> params, const ConstVectorRef<T>& grads) override;

  Eigen::Index size() const override { return exp_avg_.size(); }
  int64_t steps_taken() const override { return step_; }
  double learning_rate() const override { return config_.lr; }
  void set_learning_rate(double lr) override;
  const AdamConfig& config() const { return config_; }
  const Vector<T>& exp_avg() const { return exp_avg_; }        // m
  const Vector<T>& exp_avg_sq() const { return exp_avg_sq_; }  // v

  void save(ArchiveWriter& out, const std::string& prefix) const override;
  void load(const ArchiveReader& in, const std::string& prefix) override;

 private:
  AdamConfig config_;
  int64_t step_ = 0;
  Vector<T> exp_avg_;
  Vector<T> exp_avg_sq_;
};

namespace detail {
// Test hook (process-wide, not thread-safe): true runs the float step as the three Eigen
// expressions it replaces (adam.cpp), so a test can compare the one-pass step with them bit for bit.
extern bool g_adam_three_passes;
}  // namespace detail

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace rlrepro::optim
