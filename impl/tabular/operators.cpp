#include "tabular/operators.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "core/error.hpp"
#include "tabular/blahut_arimoto.hpp"
#include "tabular/sparsemax.hpp"

namespace rlrepro::tabular {

double sup_distance(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != y.size()) fail("sup_distance: sizes ", x.size(), " and ", y.size(), " differ");
  double d = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - y[i]));
  return d;
}

Operator parse_operator(const std::string& name) {
  if (name == "hard") return Operator::Hard;
  if (name == "soft") return Operator::Soft;
  if (name == "sparse") return Operator::Sparse;
  if (name == "empowered") return Operator::Empowered;
  fail("unknown operator '", name, "' (expected hard, soft, sparse or empowered)");
}

const char* operator_name(Operator op) {
  switch (op) {
    case Operator::Hard: return "hard";
    case Operator::Soft: return "soft";
    case Operator::Sparse: return "sparse";
    case Operator::Empowered: return "empowered";
  }
  return "?";
}

void validate(const OperatorParams& p) {
  if ((p.kind == Operator::Soft || p.kind == Operator::Sparse) && !(p.alpha > 0.0 && std::isfinite(p.alpha)))
    fail(operator_name(p.kind), " operator: alpha must be positive and finite, got ", p.alpha);
  if (p.kind == Operator::Empowered) {
    if (!(p.alpha >= 0.0 && std::isfinite(p.alpha))) fail("empowered operator: alpha must be >= 0, got ", p.alpha);
    if (!(p.beta >= 0.0 && std::isfinite(p.beta))) fail("empowered operator: beta must be >= 0, got ", p.beta);
    if (!(p.inner_tolerance > 0.0)) fail("empowered operator: inner tolerance must be positive, got ", p.inner_tolerance);
  }
}

Eigen::MatrixXd q_values(const Mdp& mdp, const Eigen::VectorXd& V, const OperatorParams& params) {
  if (V.size() != mdp.states) fail("q_values: V has ", V.size(), " entries, MDP has ", mdp.states, " states");
  const double c = params.kind == Operator::Empowered ? params.alpha : 1.0;
  Eigen::MatrixXd Q(mdp.states, mdp.actions);
  for (int s = 0; s < mdp.states; ++s)
    for (int a = 0; a < mdp.actions; ++a) {
      const double* row = mdp.row(s, a);
      double ev = 0.0;
      for (int n = 0; n < mdp.states; ++n) ev += row[n] * V[n];
      Q(s, a) = c * mdp.R(s, a) + mdp.gamma * ev;
    }
  return Q;
}

namespace {

// The one-step channel of state s: rows = actions, columns = next states.
Eigen::MatrixXd channel_of(const Mdp& mdp, int s) {
  Eigen::MatrixXd w(mdp.actions, mdp.states);
  for (int a = 0; a < mdp.actions; ++a)
    for (int n = 0; n < mdp.states; ++n) w(a, n) = mdp.P(s, a, n);
  return w;
}

// I_pi(A; S' | s) in nats = sum_a pi(a) KL(P(.|s,a) || r), r the next-state marginal under pi.
double mutual_information(const Mdp& mdp, int s, const Eigen::RowVectorXd& pi) {
  std::vector<double> r(mdp.states, 0.0);
  for (int a = 0; a < mdp.actions; ++a)
    for (int n = 0; n < mdp.states; ++n) r[n] += pi[a] * mdp.P(s, a, n);
  double info = 0.0;
  for (int a = 0; a < mdp.actions; ++a) {
    if (pi[a] <= 0.0) continue;
    for (int n = 0; n < mdp.states; ++n) {
      const double w = mdp.P(s, a, n);
      if (w > 0.0) info += pi[a] * w * std::log(w / r[n]);
    }
  }
  return info;
}

// Ties go to the lowest index, so the greedy policy is deterministic.
int argmax(const Eigen::RowVectorXd& q) {
  int best = 0;
  for (int a = 1; a < int(q.size()); ++a)
    if (q[a] > q[best]) best = a;
  return best;
}

template <typename Row>
void hard_row(const Eigen::RowVectorXd& q, double& v, Row&& pi) {
  const int best = argmax(q);
  v = q[best];
  for (int a = 0; a < int(q.size()); ++a) pi[a] = a == best ? 1.0 : 0.0;
}

}  // namespace

Backup apply_operator(const Mdp& mdp, const Eigen::VectorXd& V, const OperatorParams& params) {
  validate(params);
  const Eigen::MatrixXd Q = q_values(mdp, V, params);
  Backup out;
  out.V.resize(mdp.states);
  out.pi.resize(mdp.states, mdp.actions);
  std::vector<double> z(mdp.actions), p(mdp.actions);
  for (int s = 0; s < mdp.states; ++s) {
    const Eigen::RowVectorXd q = Q.row(s);
    switch (params.kind) {
      case Operator::Hard:
        hard_row(q, out.V[s], out.pi.row(s));
        break;
      case Operator::Soft: {
        const double m = q[argmax(q)];
        double sum = 0.0;
        for (int a = 0; a < mdp.actions; ++a) sum += out.pi(s, a) = std::exp((q[a] - m) / params.alpha);
        out.V[s] = m + params.alpha * std::log(sum);
        for (int a = 0; a < mdp.actions; ++a) out.pi(s, a) /= sum;
        break;
      }
      case Operator::Sparse: {
        for (int a = 0; a < mdp.actions; ++a) z[a] = q[a] / params.alpha;
        const auto r = sparsemax(z, p);
        out.V[s] = params.alpha * r.spmax;
        for (int a = 0; a < mdp.actions; ++a) out.pi(s, a) = p[a];
        break;
      }
      case Operator::Empowered: {
        if (params.beta == 0.0) {
          hard_row(q, out.V[s], out.pi.row(s));
          break;
        }
        const Eigen::VectorXd cost = q.transpose() / params.beta;
        const auto r = blahut_arimoto(channel_of(mdp, s), cost, params.inner_tolerance / params.beta);
        out.V[s] = params.beta * r.value;
        out.pi.row(s) = r.input.transpose();
        out.max_inner_gap = std::max(out.max_inner_gap, params.beta * r.gap);
        break;
      }
    }
  }
  return out;
}

Eigen::VectorXd regularised_reward(const Mdp& mdp, const Eigen::MatrixXd& pi, const OperatorParams& params) {
  validate(params);
  if (pi.rows() != mdp.states || pi.cols() != mdp.actions)
    fail("policy has shape ", pi.rows(), " x ", pi.cols(), ", MDP needs ", mdp.states, " x ", mdp.actions);
  const double c = params.kind == Operator::Empowered ? params.alpha : 1.0;
  Eigen::VectorXd r(mdp.states);
  for (int s = 0; s < mdp.states; ++s) {
    double v = 0.0;
    for (int a = 0; a < mdp.actions; ++a) v += pi(s, a) * c * mdp.R(s, a);
    switch (params.kind) {
      case Operator::Hard: break;
      case Operator::Soft:
        for (int a = 0; a < mdp.actions; ++a)
          if (pi(s, a) > 0.0) v -= params.alpha * pi(s, a) * std::log(pi(s, a));
        break;
      case Operator::Sparse: v += 0.5 * params.alpha * (1.0 - pi.row(s).squaredNorm()); break;
      case Operator::Empowered:
        if (params.beta > 0.0) v += params.beta * mutual_information(mdp, s, pi.row(s));
        break;
    }
    r[s] = v;
  }
  return r;
}

Eigen::VectorXd policy_evaluation(const Mdp& mdp, const Eigen::MatrixXd& pi, const OperatorParams& params) {
  const Eigen::VectorXd r = regularised_reward(mdp, pi, params);
  Eigen::MatrixXd system = Eigen::MatrixXd::Identity(mdp.states, mdp.states);
  for (int s = 0; s < mdp.states; ++s)
    for (int a = 0; a < mdp.actions; ++a)
      for (int n = 0; n < mdp.states; ++n) system(s, n) -= mdp.gamma * pi(s, a) * mdp.P(s, a, n);
  return system.partialPivLu().solve(r);
}

Eigen::VectorXd true_return(const Mdp& mdp, const Eigen::MatrixXd& pi) {
  return policy_evaluation(mdp, pi, OperatorParams{Operator::Hard});
}

namespace {
Solution finish(const Mdp& mdp, const OperatorParams& params, Backup&& b, int iterations, double residual) {
  Solution sol;
  sol.Q = q_values(mdp, b.V, params);
  sol.V = std::move(b.V);
  sol.pi = std::move(b.pi);
  sol.iterations = iterations;
  sol.residual = residual;
  return sol;
}
double stop_threshold(double gamma, double tol) { return gamma == 0.0 ? INFINITY : tol * (1.0 - gamma) / gamma; }
}  // namespace

Solution value_iteration(const Mdp& mdp, const OperatorParams& params, double tol, int max_iterations) {
  validate(mdp);
  if (!(tol > 0.0)) fail("value iteration: tolerance must be positive, got ", tol);
  Eigen::VectorXd V = Eigen::VectorXd::Zero(mdp.states);
  const double threshold = stop_threshold(mdp.gamma, tol);
  for (int it = 1; it <= max_iterations; ++it) {
    Backup b = apply_operator(mdp, V, params);
    const double residual = sup_distance(b.V, V);
    if (residual <= threshold) return finish(mdp, params, std::move(b), it, residual);
    V = b.V;
  }
  fail(operator_name(params.kind), " value iteration did not reach tolerance ", tol, " in ", max_iterations, " iterations");
}

Solution policy_iteration(const Mdp& mdp, const OperatorParams& params, double tol, int max_iterations) {
  validate(mdp);
  if (!(tol > 0.0)) fail("policy iteration: tolerance must be positive, got ", tol);
  Eigen::MatrixXd pi = Eigen::MatrixXd::Constant(mdp.states, mdp.actions, 1.0 / mdp.actions);
  const double threshold = stop_threshold(mdp.gamma, tol);
  for (int it = 1; it <= max_iterations; ++it) {
    const Eigen::VectorXd V = policy_evaluation(mdp, pi, params);
    Backup b = apply_operator(mdp, V, params);  // improvement: the maximising policy of T V^pi
    const double residual = sup_distance(b.V, V);
    if (residual <= threshold) return finish(mdp, params, std::move(b), it, residual);
    pi = b.pi;
  }
  fail(operator_name(params.kind), " policy iteration did not reach tolerance ", tol, " in ", max_iterations, " iterations");
}

}  // namespace rlrepro::tabular
