#pragma once
// Blahut-Arimoto for a discrete memoryless channel W(y|x), in the "capacity with a linear reward"
// form that serves both empowerment (reward 0) and the empowered Bellman operator:
//
//   maximise over input distributions p:  F(p) = sum_x p(x) c(x) + I(p; W)      (natural log)
//
// With r(y) = sum_x p(x) W(y|x) and D(x) = c(x) + KL(W(.|x) || r), F(p) = sum_x p(x) D(x), and
// for every r, F(p') <= max_x D(x) for all p' (because I(p') = min_r sum_x p'(x) KL(W_x || r)).
// So each iterate brackets the maximum: lower = <p, D> <= max F <= upper = max_x D(x).
// Update: p(x) <- p(x) exp(D(x)) / Z, which is the alternating maximisation of
// sum_x p(x) [c(x) + sum_y W(y|x) log q(x|y) - log p(x)] over q (q = posterior of p) and then p.
// Stop when upper - lower < tolerance (Arimoto's stopping rule, generalised to the reward term).
// Everything is done on log p, with the output marginal through log-sum-exp, so inputs whose
// probability underflows keep a finite log and the bounds stay finite.
#include <vector>

#include <Eigen/Core>

namespace rlrepro::tabular {

struct BlahutArimotoResult {
  double value = 0.0;  // lower bound F(p) at the final p (nats)
  double gap = 0.0;    // upper - lower bound (nats); max F lies in [value, value + gap]
  int iterations = 0;
  Eigen::VectorXd input;  // the final p
};

// channel: rows are inputs x, columns outputs y, each row a distribution. reward: one per input
// (empty = zero). Throws Error if the gap has not fallen below tolerance within max_iterations.
BlahutArimotoResult blahut_arimoto(const Eigen::MatrixXd& channel, const Eigen::VectorXd& reward,
                                   double tolerance, int max_iterations = 1000000,
                                   const Eigen::VectorXd* initial_input = nullptr);

// Channel capacity in bits (reward 0); gap also in bits.
struct CapacityBits {
  double bits = 0.0;
  double gap_bits = 0.0;
  int iterations = 0;
};
CapacityBits channel_capacity_bits(const Eigen::MatrixXd& channel, double tolerance_bits);

}  // namespace rlrepro::tabular
