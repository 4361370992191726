#include "algos/common/exploration_noise.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rlrepro::algos {

OrnsteinUhlenbeckNoise::OrnsteinUhlenbeckNoise(int dim, double theta, double sigma, double dt, double mu)
    : theta_(theta), sigma_(sigma), dt_(dt), mu_(mu) {
  if (dim <= 0) fail("Ornstein-Uhlenbeck noise: dimension must be positive, got ", dim);
  if (!(dt > 0) || !std::isfinite(dt)) fail("Ornstein-Uhlenbeck noise: ou_dt must be > 0, got ", dt);
  if (!(theta > 0) || !(theta * dt < 2))
    fail("Ornstein-Uhlenbeck noise: ou_theta = ", theta, " with ou_dt = ", dt,
         " is not stable; need 0 < theta * dt < 2");
  if (!(sigma >= 0) || !std::isfinite(sigma)) fail("Ornstein-Uhlenbeck noise: ou_sigma must be >= 0, got ", sigma);
  x_ = Eigen::VectorXd::Constant(dim, mu);
}

const Eigen::VectorXd& OrnsteinUhlenbeckNoise::sample(Rng& rng) {
  const double diffusion = sigma_ * std::sqrt(dt_);
  for (Eigen::Index i = 0; i < x_.size(); ++i) x_[i] += theta_ * (mu_ - x_[i]) * dt_ + diffusion * rng.normal();
  return x_;
}

void OrnsteinUhlenbeckNoise::save(ArchiveWriter& w, const std::string& prefix) const {
  w.put_array(prefix + ".state", x_.data(), {static_cast<int64_t>(x_.size())});
}

void OrnsteinUhlenbeckNoise::load(const ArchiveReader& r, const std::string& prefix) {
  r.get_array(prefix + ".state", x_.data(), {static_cast<int64_t>(x_.size())});
}

}  // namespace rlrepro::algos
