// Check 6: identifiability of the dueling decomposition (the D3QN paper's eqs. 2-3). Expected values
// are closed forms: with Q = V + A, (V + c, A - c) gives the same Q; with Q = V + A - mean_a A,
// mean_a Q = V + mean A - mean A = V exactly (and max_a Q = V for the max variant), and shifting V by c
// shifts every Q by c, so no other V reproduces Q.
#include <cmath>
#include <vector>

#include "checks/checks.hpp"
#include "checks/common.hpp"

#if __has_include("nn/dueling.hpp") && __has_include("nn/linear.hpp")
#include "nn/dueling.hpp"
#include "nn/linear.hpp"
#define RLREPRO_CHECK_HAS_NN 1
#else
#define RLREPRO_CHECK_HAS_NN 0
#endif

namespace rlrepro::checks {

namespace {

using Mat = Eigen::MatrixXd;

double max_abs(const Mat& m) {
  double v = 0.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) v = std::max(v, std::abs(m(i, j)));
  return v;
}

// Mean or max of each column (one column per state / batch entry) as a 1 x B row.
Mat column_mean(const Mat& q) {
  Mat m(1, q.cols());
  for (Eigen::Index j = 0; j < q.cols(); ++j) m(0, j) = q.col(j).sum() / double(q.rows());
  return m;
}
Mat column_max(const Mat& q) {
  Mat m(1, q.cols());
  for (Eigen::Index j = 0; j < q.cols(); ++j) {
    double v = -INFINITY;
    for (Eigen::Index i = 0; i < q.rows(); ++i) v = std::max(v, q(i, j));
    m(0, j) = v;
  }
  return m;
}

// Aggregations written out independently of impl/nn: naive, mean-subtracted, max-subtracted.
Mat aggregate(const Mat& v, const Mat& a, int mode) {
  Mat centre = mode == 0 ? Mat::Zero(1, a.cols()) : mode == 1 ? column_mean(a) : column_max(a);
  Mat q(a.rows(), a.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) q(i, j) = v(0, j) + a(i, j) - centre(0, j);
  return q;
}

Mat random_matrix(Rng& rng, Eigen::Index rows, Eigen::Index cols, double scale) {
  Mat m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = scale * rng.normal();
  return m;
}

}  // namespace

CheckResult check_dueling_identifiability() {
  CheckResult r = begin_check("dueling-identifiability");
  Rng rng(6);
  constexpr int kActions = 5, kStates = 50;
  constexpr double kShift = 3.0, kRound = 1e-12;
  const Mat v = random_matrix(rng, 1, kStates, 2.0), a = random_matrix(rng, kActions, kStates, 1.0);
  const Mat v_shift = v.array() + kShift, a_shift = a.array() - kShift;

  // Tables.
  r.near("Q = V + A: max |Q(V, A) - Q(V + c, A - c)| (same Q from a different V)", 0.0,
         max_abs(aggregate(v, a, 0) - aggregate(v_shift, a_shift, 0)), kRound);
  const Mat q_mean = aggregate(v, a, 1), q_max = aggregate(v, a, 2);
  r.near("mean-subtracted: max_s |mean_a Q - V|", 0.0, max_abs(column_mean(q_mean) - v), kRound);
  r.near("mean-subtracted: max |(Q - mean_a Q) - (A - mean_a A)| (A recovered up to its centring)", 0.0,
         max_abs(q_mean - aggregate(column_mean(q_mean), a, 1)), kRound);
  r.near("mean-subtracted: (V + c, A - c) shifts every Q by exactly c", 0.0,
         max_abs((aggregate(v_shift, a_shift, 1) - q_mean).array() - kShift), kRound);
  r.near("max-subtracted: max_s |max_a Q - V|", 0.0, max_abs(column_max(q_max) - v), kRound);

#if RLREPRO_CHECK_HAS_NN
  // Through the dueling head: features -> Linear value (1 out) and Linear advantage (nA out) ->
  // nn::dueling_forward. Shifting the value layer's bias by c and the advantage layer's by -c leaves
  // V + A unchanged but moves the head's Q by c (mean mode), so the head's V is pinned by its Q.
  {
    constexpr int kFeatures = 8, kBatch = 64;
    nn::Linear<double> value_layer(kFeatures, 1), advantage_layer(kFeatures, kActions);
    const Eigen::Index n_params = value_layer.param_count() + advantage_layer.param_count();
    Eigen::VectorXd params(n_params), grads = Eigen::VectorXd::Zero(n_params);
    for (Eigen::Index i = 0; i < n_params; ++i) params[i] = 0.5 * rng.normal();
    value_layer.bind(params.data(), grads.data());
    advantage_layer.bind(params.data() + value_layer.param_count(), grads.data() + value_layer.param_count());
    const Mat x = random_matrix(rng, kFeatures, kBatch, 1.0);
    Mat hv(1, kBatch), ha(kActions, kBatch), q(kActions, kBatch), q2(kActions, kBatch);
    auto head = [&](nn::DuelingMode mode, Mat& out) {
      value_layer.forward(x, hv);
      advantage_layer.forward(x, ha);
      nn::dueling_forward<double>(hv, ha, mode, out);
    };
    head(nn::DuelingMode::Mean, q);
    r.near("dueling head (mean): max |mean_a Q - V stream|", 0.0, max_abs(column_mean(q) - hv), kRound);
    const Mat hv0 = hv, ha0 = ha;
    value_layer.bias[0] += kShift;
    advantage_layer.bias.array() -= kShift;
    head(nn::DuelingMode::Mean, q2);
    r.near("dueling head: V + A unchanged by bias shifts (+c, -c)", 0.0, max_abs((hv.replicate(kActions, 1) + ha) - (hv0.replicate(kActions, 1) + ha0)), kRound);
    r.near("dueling head (mean): the same shifts move every Q by exactly c", 0.0, max_abs((q2 - q).array() - kShift), kRound);
    head(nn::DuelingMode::Max, q);
    r.near("dueling head (max): max |max_a Q - V stream|", 0.0, max_abs(column_max(q) - hv), kRound);
    r.detail["head"] = "nn::Linear value and advantage layers + nn::dueling_forward (double)";
  }
#else
  r.detail["head"] = "not checked: impl/nn/dueling.hpp is not in this tree";
#endif
  r.detail["states"] = kStates;
  r.detail["actions"] = kActions;
  r.detail["shift_c"] = kShift;
  return r;
}

}  // namespace rlrepro::checks
