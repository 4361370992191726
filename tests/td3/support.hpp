#pragma once
// Shared by the DDPG/TD3 tests: central finite differences (the independent computation every
// analytic gradient is checked against), independent forward passes and tiny double batches.
#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "algos/deterministic/deterministic_core.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos::testing {

// d f / d x_i by (f(x + h e_i) - f(x - h e_i)) / 2h for every coordinate (restored afterwards).
template <typename Derived>
Eigen::VectorXd numeric_gradient(Eigen::MatrixBase<Derived>& x, const std::function<double()>& f, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x(i);
    x(i) = saved + h;
    const double up = f();
    x(i) = saved - h;
    const double down = f();
    x(i) = saved;
    g(i) = (up - down) / (2 * h);
  }
  return g;
}

// Central differences with h = 1e-6 on O(1) smooth functions err by < 1e-8; a ReLU kink crossed
// by +-h would show as an O(1) error, which the tiny random nets here make vanishingly unlikely.
inline void expect_gradients_close(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric, const char* what) {
  ASSERT_EQ(analytic.size(), numeric.size()) << what;
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < analytic.size(); ++i)
    ASSERT_NEAR(analytic(i), numeric(i), 1e-6 * scale) << what << " coordinate " << i;
}

struct TinyBatch {
  Eigen::MatrixXd obs, action, next_obs;
  Eigen::RowVectorXd reward, terminated;
  DeterministicBatch<double> view() const { return {obs, action, next_obs, reward, terminated}; }
};

inline TinyBatch tiny_batch(int obs_dim, int act_dim, int B, uint64_t seed) {
  Rng rng(seed);
  TinyBatch b;
  b.obs.resize(obs_dim, B);
  b.next_obs.resize(obs_dim, B);
  b.action.resize(act_dim, B);
  b.reward.resize(B);
  b.terminated.resize(B);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < b.next_obs.size(); ++i) b.next_obs(i) = rng.normal();
  for (Eigen::Index i = 0; i < b.action.size(); ++i) b.action(i) = rng.uniform(-0.9, 0.9);
  for (int i = 0; i < B; ++i) {
    b.reward(i) = rng.normal();
    b.terminated(i) = i % 3 == 1 ? 1.0 : 0.0;
  }
  return b;
}

// A net's output computed from scratch, layer by layer, from its flat parameters (W column-major
// out x in, then b, per Linear), independent of Sequential's forward.
inline Eigen::MatrixXd independent_forward(const nn::Sequential<double>& net, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd h = x;
  Eigen::Index offset = 0;
  for (size_t i = 0; i < net.layer_count(); ++i) {
    const auto& layer = net.layer(i);
    if (const auto* l = std::get_if<nn::Linear<double>>(&layer)) {
      const int in = l->in_features(), out = l->out_features();
      const Eigen::Map<const Eigen::MatrixXd> W(net.params().data() + offset, out, in);
      const Eigen::Map<const Eigen::VectorXd> b(net.params().data() + offset + Eigen::Index(in) * out, out);
      h = ((W * h).colwise() + b).eval();
      offset += Eigen::Index(in) * out + out;
    } else if (const auto* a = std::get_if<nn::Activation>(&layer)) {
      if (*a == nn::Activation::ReLU) h = h.cwiseMax(0.0);
      else if (*a == nn::Activation::Tanh) h = h.array().tanh().matrix();
    }
  }
  return h;
}

// Q(s, a) of a DeterministicCritic from independent forwards of its parts.
inline Eigen::RowVectorXd independent_q(DeterministicCritic<double>& q, const Eigen::MatrixXd& obs,
                                        const Eigen::MatrixXd& act) {
  const Eigen::MatrixXd state = q.has_trunk() ? independent_forward(q.trunk(), obs) : obs;
  Eigen::MatrixXd in(state.rows() + act.rows(), obs.cols());
  in << state, act;
  return independent_forward(q.head(), in);
}

inline void perturb(nn::Sequential<double>& net, uint64_t seed, double scale) {
  Rng rng(seed);
  for (Eigen::Index i = 0; i < net.params().size(); ++i) net.params()(i) += rng.normal(0, scale);
}

inline DeterministicSettings tiny(DeterministicSettings s, int batch = 6) {
  s.actor_hidden = {5, 4};
  s.critic_hidden = {5, 4};
  s.batch_size = batch;
  return s;
}

}  // namespace rlrepro::algos::testing
