#pragma once
// Exploration noise of the deterministic-policy learners (DDPG, TD3), added to the actor's action
// in the unit box [-1, 1]^|A| before clipping.
//
// Gaussian: n ~ N(0, sigma^2) per dimension, independent in time (TD3 / OurDDPG: sigma = 0.1 of
// max_action, sfujim/TD3 main.py --expl_noise).
//
// Ornstein-Uhlenbeck (Lillicrap et al. 2016, Sec. 7: theta = 0.15, sigma = 0.2), Euler-Maruyama
// discretisation of dx = theta (mu - x) dt + sigma dW with step dt:
//     x_{k+1} = x_k + theta (mu - x_k) dt + sigma sqrt(dt) eps_k,   eps_k ~ N(0, 1).
// With dt = 1 this is rllab's OUStrategy (x += theta (mu - x) + sigma randn), the form of that era's
// DDPG code. Stationary law: x - mu is AR(1) with phi = 1 - theta dt and innovation variance
// sigma^2 dt, so Var = phi^2 Var + sigma^2 dt, i.e.
//     Var_inf = sigma^2 dt / (1 - (1 - theta dt)^2) = sigma^2 / (theta (2 - theta dt)),
// which tends to the continuous process's sigma^2 / (2 theta) as dt -> 0 (at dt = 1, theta = 0.15,
// sigma = 0.2: 0.1441 against 0.1333). Lag-1 autocorrelation: phi. Stable for 0 < theta dt < 2.
// The state starts at mu and is reset to mu at every episode boundary (Lillicrap's Algorithm 1
// initialises a random process per episode).
#include <string>

#include <Eigen/Core>

#include "core/archive.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos {

class OrnsteinUhlenbeckNoise {
 public:
  OrnsteinUhlenbeckNoise() = default;
  OrnsteinUhlenbeckNoise(int dim, double theta, double sigma, double dt = 1.0, double mu = 0.0);

  int dim() const { return static_cast<int>(x_.size()); }
  double theta() const { return theta_; }
  double sigma() const { return sigma_; }
  double dt() const { return dt_; }
  // The exact stationary variance of this discretisation (see above).
  double stationary_variance() const { return sigma_ * sigma_ / (theta_ * (2.0 - theta_ * dt_)); }

  // Advances every dimension one step (normals drawn in dimension order) and returns the state.
  const Eigen::VectorXd& sample(Rng& rng);
  const Eigen::VectorXd& state() const { return x_; }
  void reset() { x_.setConstant(mu_); }

  void save(ArchiveWriter& w, const std::string& prefix) const;
  void load(const ArchiveReader& r, const std::string& prefix);

 private:
  double theta_ = 0.15, sigma_ = 0.2, dt_ = 1.0, mu_ = 0.0;
  Eigen::VectorXd x_;
};

}  // namespace rlrepro::algos
