#include "tabular/blahut_arimoto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace rlrepro::tabular {

namespace {
// A plain loop: GCC 12 warns falsely (-Wmaybe-uninitialized) on Eigen's AVX-512 maxCoeff.
double max_of(const Eigen::VectorXd& v) {
  double m = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < v.size(); ++i) m = std::max(m, v[i]);
  return m;
}
}  // namespace

BlahutArimotoResult blahut_arimoto(const Eigen::MatrixXd& channel, const Eigen::VectorXd& reward,
                                   double tolerance, int max_iterations, const Eigen::VectorXd* initial_input) {
  const Eigen::Index nx = channel.rows(), ny = channel.cols();
  if (nx == 0 || ny == 0) fail("Blahut-Arimoto: empty channel");
  if (reward.size() != 0 && reward.size() != nx) fail("Blahut-Arimoto: reward has ", reward.size(), " entries, channel has ", nx, " inputs");
  if (!(tolerance > 0.0)) fail("Blahut-Arimoto: tolerance must be positive, got ", tolerance);
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();

  // sum_y W log W per input (negative conditional entropy), and log W for the marginal.
  Eigen::VectorXd neg_entropy = Eigen::VectorXd::Zero(nx);
  Eigen::MatrixXd log_w(nx, ny);
  for (Eigen::Index x = 0; x < nx; ++x)
    for (Eigen::Index y = 0; y < ny; ++y) {
      const double w = channel(x, y);
      log_w(x, y) = w > 0.0 ? std::log(w) : kNegInf;
      if (w > 0.0) neg_entropy[x] += w * log_w(x, y);
    }

  Eigen::VectorXd log_p(nx);
  if (initial_input) {
    for (Eigen::Index x = 0; x < nx; ++x) log_p[x] = std::log(std::max((*initial_input)[x], 1e-300));
  } else {
    log_p.setConstant(-std::log(double(nx)));
  }
  Eigen::VectorXd log_r(ny), d(nx), p(nx);
  BlahutArimotoResult out;
  for (int it = 1;; ++it) {
    for (Eigen::Index y = 0; y < ny; ++y) {
      double m = kNegInf;
      for (Eigen::Index x = 0; x < nx; ++x) m = std::max(m, log_p[x] + log_w(x, y));
      if (m == kNegInf) {
        log_r[y] = kNegInf;  // no input reaches y: it never appears in any KL below
        continue;
      }
      double s = 0.0;
      for (Eigen::Index x = 0; x < nx; ++x) s += std::exp(log_p[x] + log_w(x, y) - m);
      log_r[y] = m + std::log(s);
    }
    for (Eigen::Index x = 0; x < nx; ++x) {
      double cross = 0.0;
      for (Eigen::Index y = 0; y < ny; ++y)
        if (channel(x, y) > 0.0) cross += channel(x, y) * log_r[y];
      d[x] = (reward.size() ? reward[x] : 0.0) + neg_entropy[x] - cross;
    }
    // Scalar loops on purpose: GCC 12 warns falsely on Eigen's AVX-512 exp/max reductions.
    double mass = 0.0, weighted = 0.0;
    for (Eigen::Index x = 0; x < nx; ++x) {
      p[x] = std::exp(log_p[x]);
      mass += p[x];
      weighted += p[x] * d[x];
    }
    const double lower = weighted / mass;
    const double upper = max_of(d);
    out.value = lower;
    out.gap = std::max(upper - lower, 0.0);
    out.iterations = it;
    if (out.gap < tolerance) break;
    if (it >= max_iterations)
      fail("Blahut-Arimoto: bound gap ", out.gap, " still above tolerance ", tolerance, " after ", it, " iterations");
    // p <- p exp(D - max D) / Z, in logs.
    for (Eigen::Index x = 0; x < nx; ++x) log_p[x] += d[x] - upper;
    const double m = max_of(log_p);
    double z = 0.0;
    for (Eigen::Index x = 0; x < nx; ++x) z += std::exp(log_p[x] - m);
    const double log_z = m + std::log(z);
    for (Eigen::Index x = 0; x < nx; ++x) log_p[x] -= log_z;
  }
  out.input = p;
  double total = 0.0;
  for (Eigen::Index x = 0; x < nx; ++x) total += p[x];
  for (Eigen::Index x = 0; x < nx; ++x) out.input[x] /= total;
  return out;
}

CapacityBits channel_capacity_bits(const Eigen::MatrixXd& channel, double tolerance_bits) {
  const auto r = blahut_arimoto(channel, Eigen::VectorXd(), tolerance_bits * std::log(2.0));
  return {r.value / std::log(2.0), r.gap / std::log(2.0), r.iterations};
}

}  // namespace rlrepro::tabular
