#pragma once
// Bellman optimality operators on a finite MDP, each with value iteration and (regularised) policy
// evaluation / iteration. With Q(s,a) = R(s,a) + gamma sum_s' P(s'|s,a) V(s'):
//   hard:      V(s) = max_a Q(s,a)                      pi = greedy (ties -> lowest index)
//   soft:      V(s) = alpha log sum_a exp(Q(s,a)/alpha) pi = softmax(Q/alpha)   (Shannon, natural log)
//   sparse:    V(s) = alpha spmax(Q(s,.)/alpha)         pi = sparsemax(Q/alpha) (sparse Tsallis)
// Each is max_pi sum_a pi(a) Q(s,a) + Omega(pi(.|s)) with Omega = 0, alpha H(pi), alpha/2 (1 - ||pi||^2).
//
// empowered (the unified operator of the EAC paper, eq. 8, one-step):
//   V(s) = max_pi sum_a pi(a) sum_s' P(s'|s,a) [alpha R(s,a) + beta log(q(a|s',s)/pi(a)) + gamma V(s')]
// with q(a|s',s) = P(s'|s,a) pi(a) / sum_b P(s'|s,b) pi(b) the inverse dynamics (posterior) of pi.
// Here Q(s,a) = alpha R(s,a) + gamma P V, and the inner objective is sum_a pi(a) Q(s,a) + beta I_pi(A; S'|s).
// How the inner max is solved (impl in blahut_arimoto.cpp): write log q = log P + log pi - log r with
// r(s') = sum_a pi(a) P(s'|s,a); then the objective is J(pi) = max_q sum_a pi(a) [Q(s,a) +
// beta sum_s' P log q(a|s') - beta log pi(a)], and alternating the two maximisations gives
//   q <- posterior of pi;   pi(a) <- exp((sum_s' P(s'|s,a) [alpha R + beta log q(a|s') + gamma V(s')]) / beta) / Z,
// i.e. pi(a) <- pi(a) exp(D(a)) / Z with D(a) = Q(s,a)/beta + KL(P(.|s,a) || r). This is Blahut-Arimoto
// for capacity with a linear reward. Why it reaches the max: J is concave in pi (a linear term plus
// beta times mutual information, which is concave in the input distribution), the alternating
// maximisation of the jointly concave auxiliary function converges to its supremum (Csiszar &
// Tusnady 1984), and every iterate brackets the optimum: beta <pi, D> <= max_pi J <= beta max_a D(a)
// (the upper bound because I(pi') <= sum_a pi'(a) KL(P_a || r) for every r). Convergence criterion:
// stop when beta (max_a D(a) - <pi, D>) < inner_tolerance, so the returned V(s) is within
// inner_tolerance below the true max. beta = 0 reduces to the hard operator on alpha R.
#include <string>

#include <Eigen/Core>

#include "tabular/mdp.hpp"

namespace rlrepro::tabular {

enum class Operator { Hard, Soft, Sparse, Empowered };

// sup_i |x_i - y_i| (a scalar loop: GCC 12 warns falsely on Eigen's AVX-512 reductions).
double sup_distance(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

Operator parse_operator(const std::string& name);  // "hard" | "soft" | "sparse" | "empowered"
const char* operator_name(Operator op);

struct OperatorParams {
  Operator kind = Operator::Hard;
  double alpha = 1.0;  // soft/sparse: temperature; empowered: reward scale
  double beta = 1.0;   // empowered: empowerment scale
  double inner_tolerance = 1e-12;  // empowered: Blahut-Arimoto value gap per state
};

void validate(const OperatorParams& params);

// Q(s,a) = c R(s,a) + gamma sum_s' P V(s'), c = alpha for the empowered operator, 1 otherwise.
Eigen::MatrixXd q_values(const Mdp& mdp, const Eigen::VectorXd& V, const OperatorParams& params);

struct Backup {
  Eigen::VectorXd V;        // (T V)(s)
  Eigen::MatrixXd pi;       // S x A: the maximising policy
  double max_inner_gap = 0;  // empowered: largest Blahut-Arimoto bound gap (value units)
};
Backup apply_operator(const Mdp& mdp, const Eigen::VectorXd& V, const OperatorParams& params);

// r_pi(s) = sum_a pi(a|s) c R(s,a) + Omega_s(pi(.|s)): the per-step reward whose discounted sum is
// the regularised objective (for empowered, Omega_s = beta I_pi(A; S'|s)).
Eigen::VectorXd regularised_reward(const Mdp& mdp, const Eigen::MatrixXd& pi, const OperatorParams& params);
// V^pi = (I - gamma P_pi)^{-1} r_pi, by a dense LU solve.
Eigen::VectorXd policy_evaluation(const Mdp& mdp, const Eigen::MatrixXd& pi, const OperatorParams& params);
// Unregularised return of pi (Omega = 0, reward scale 1): what the policy actually earns.
Eigen::VectorXd true_return(const Mdp& mdp, const Eigen::MatrixXd& pi);

struct Solution {
  Eigen::VectorXd V;
  Eigen::MatrixXd Q;
  Eigen::MatrixXd pi;
  int iterations = 0;
  double residual = 0.0;  // sup |T V_prev - V_prev| at the last step
};

// Both stop when gamma/(1-gamma) * residual < tol, which bounds sup |V - V*| by tol (plus the inner
// gap for the empowered operator). Throw Error if max_iterations pass first.
Solution value_iteration(const Mdp& mdp, const OperatorParams& params, double tol = 1e-10, int max_iterations = 1000000);
Solution policy_iteration(const Mdp& mdp, const OperatorParams& params, double tol = 1e-10, int max_iterations = 10000);

}  // namespace rlrepro::tabular
