// The analytic check of EAC's empowerment estimate (issue 9). World: s' = s + a + n, n ~ N(0, sn^2),
// 1-D; policy fixed to a ~ N(0, sa^2); states s ~ N(0, 1). The one-step empowerment of this policy
// is the mutual information of a Gaussian channel, I(a; s'|s) = 1/2 ln(1 + sa^2 / sn^2) (Cover &
// Thomas eq. 9.16 with signal power sa^2 and noise power sn^2), for every s.
//
// The EAC models are trained as EacCore trains them: P_xi by eq. 12 on sampled (s, a, s'), p_chi by
// eq. 11 on policy actions and next states sampled from P_xi (detached), both with Adam, and the
// learned models' estimate mean f = mean[log p_chi(a|s, s^) - log pi(a)], s^ ~ P_xi(.|s, a), must land
// within 10% of the closed form. Sizes: 32-32 ReLU models, batch 256, 3,000 steps, lr 1e-3, fresh
// samples each step; the estimate averages 20,000 fresh samples (its Monte-Carlo standard error is
// about 0.01, 1% of the target).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "algos/eac/gaussian_model.hpp"
#include "optim/adam.hpp"

namespace rlrepro::algos {
namespace {

struct World {
  double sigma_a, sigma_n;
  Rng rng;
  void sample(Eigen::MatrixXd& s, Eigen::MatrixXd& a, Eigen::MatrixXd& s_next) {
    for (Eigen::Index i = 0; i < s.cols(); ++i) {
      s(0, i) = rng.normal();
      a(0, i) = sigma_a * rng.normal();
      s_next(0, i) = s(0, i) + a(0, i) + sigma_n * rng.normal();
    }
  }
  double log_pi(double a) const {
    return -0.5 * (a / sigma_a) * (a / sigma_a) - std::log(sigma_a) - 0.5 * std::log(2 * std::numbers::pi);
  }
};

double learned_empowerment(double sigma_a, double sigma_n, uint64_t seed) {
  const int B = 256, steps = 3000, eval_n = 20000;
  Rng init(seed, 1);
  World world{sigma_a, sigma_n, Rng(seed, 2)};
  Rng noise(seed, 3);
  GaussianModel<double> transition(1, 1, 1, {32, 32}, init, -10.0, 2.0, true);
  GaussianModel<double> inverse(1, 1, 1, {32, 32}, init, -10.0, 2.0, false);
  optim::AdamConfig cfg;
  cfg.lr = 1e-3;
  optim::Adam<double> t_opt(transition.net().param_count(), cfg), i_opt(inverse.net().param_count(), cfg);
  auto tp = transition.make_pass(B), ip = inverse.make_pass(B);
  Eigen::MatrixXd s(1, B), a(1, B), s_next(1, B), eta(1, B);
  const Eigen::MatrixXd dlogp = Eigen::MatrixXd::Constant(1, B, -1.0 / B);
  for (int step = 0; step < steps; ++step) {
    world.sample(s, a, s_next);
    transition.net().zero_grad();  // eq. 12
    transition.forward(s, a, tp);
    transition.log_prob(s_next, tp);
    transition.log_prob_backward(s_next, dlogp, tp);
    transition.backward_params(tp);
    for (Eigen::Index i = 0; i < B; ++i) eta(0, i) = noise.normal();
    transition.forward(s, a, tp);  // eq. 11: s^ ~ P_xi(.|s, a) with the model before this step
    transition.sample(eta, tp);
    inverse.net().zero_grad();
    inverse.forward(s, tp.sample.leftCols(B), ip);
    inverse.log_prob(a, ip);
    inverse.log_prob_backward(a, dlogp, ip);
    inverse.backward_params(ip);
    t_opt.step(transition.net().params(), transition.net().grads());
    i_opt.step(inverse.net().params(), inverse.net().grads());
  }
  double sum = 0;
  for (int done = 0; done < eval_n; done += B) {
    world.sample(s, a, s_next);
    for (Eigen::Index i = 0; i < B; ++i) eta(0, i) = noise.normal();
    transition.forward(s, a, tp);
    transition.sample(eta, tp);
    inverse.forward(s, tp.sample.leftCols(B), ip);
    inverse.log_prob(a, ip);
    for (Eigen::Index i = 0; i < B; ++i) sum += ip.logp(i) - world.log_pi(a(0, i));
  }
  const int n = ((eval_n + B - 1) / B) * B;
  return sum / n;
}

void expect_learned_empowerment_near_closed_form(double sigma_a, double sigma_n) {
  const double exact = 0.5 * std::log(1 + sigma_a * sigma_a / (sigma_n * sigma_n));
  const double learned = learned_empowerment(sigma_a, sigma_n, 7);
  std::printf("sigma_a %.2f sigma_n %.2f: closed form %.4f, learned %.4f\n", sigma_a, sigma_n, exact, learned);
  EXPECT_NEAR(learned, exact, 0.1 * exact);
}

TEST(EacEmpowerment, LinearGaussianWorldHighSignalToNoise) { expect_learned_empowerment_near_closed_form(1.0, 0.5); }
TEST(EacEmpowerment, LinearGaussianWorldLowSignalToNoise) { expect_learned_empowerment_near_closed_form(0.5, 1.0); }

}  // namespace
}  // namespace rlrepro::algos
