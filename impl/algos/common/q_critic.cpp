#include "algos/common/q_critic.hpp"

#include "algos/common/input_gradient.hpp"
#include "core/error.hpp"
#include "nn/init.hpp"

namespace rlrepro::algos {

namespace {
// The columns copied here are 1 to a few hundred values, mostly short. The functions that copy them
// are compiled without GCC's loop-to-memmove rewrite: a memmove call and its size dispatch cost
// more than copying 3 or 4 floats in place.
#define RLREPRO_INLINE_COPIES __attribute__((optimize("no-tree-loop-distribute-patterns")))
template <typename T>
[[gnu::always_inline]] inline void copy_values(const T* src, Eigen::Index n, T* dst) {
  for (Eigen::Index i = 0; i < n; ++i) dst[i] = src[i];
}
}  // namespace

template <typename T>
QCritic<T>::QCritic(int obs_dim, int action_dim, const std::vector<int>& hidden, Rng& init_rng)
    : obs_dim_(obs_dim), action_dim_(action_dim),
      net_(nn::make_mlp<T>(obs_dim + action_dim, hidden, 1, nn::Activation::ReLU)) {
  if (obs_dim <= 0 || action_dim <= 0) fail("QCritic: obs_dim and action_dim must be positive, got ", obs_dim, ", ", action_dim);
  nn::init_pytorch_default(net_, init_rng);
}

template <typename T>
typename QCritic<T>::Pass QCritic<T>::make_pass(int max_batch) const {
  Pass p;
  p.ws = net_.make_workspace(max_batch);
  return p;
}

template <typename T>
RLREPRO_INLINE_COPIES Eigen::Block<nn::Mat<T>> QCritic<T>::forward(const nn::ConstMatRef<T>& obs,
                                                                   const nn::ConstMatRef<T>& action, Pass& pass) const {
  const Eigen::Index batch = obs.cols();
  if (obs.rows() != obs_dim_ || action.rows() != action_dim_ || action.cols() != batch)
    fail("QCritic::forward: obs is ", obs.rows(), "x", obs.cols(), " and action ", action.rows(), "x", action.cols(),
         ", expected ", obs_dim_, "xB and ", action_dim_, "xB");
  if (batch <= 0 || batch > pass.ws.max_batch)
    fail("QCritic::forward: batch ", batch, " outside the pass's 1..", pass.ws.max_batch);
  // The concatenation goes straight into the network's input buffer (forward() then copies
  // nothing), column by column over raw pointers.
  T* in = pass.ws.input.data();
  const Eigen::Index rows = obs_dim_ + action_dim_;
  for (Eigen::Index b = 0; b < batch; ++b) {
    copy_values(obs.col(b).data(), obs_dim_, in + b * rows);
    copy_values(action.col(b).data(), action_dim_, in + b * rows + obs_dim_);
  }
  pass.batch = static_cast<int>(batch);
  return net_.forward(pass.ws.input.leftCols(batch), pass.ws);
}

template <typename T>
void QCritic<T>::backward_params(Pass& pass, const nn::ConstMatRef<T>& dq) {
  net_.backward(pass.ws, dq);
}

template <typename T>
void QCritic<T>::action_gradient(Pass& pass, const nn::ConstMatRef<T>& dq, nn::MatRef<T> daction) const {
  const int batch = pass.batch;
  if (daction.rows() != action_dim_ || daction.cols() != batch)
    fail("QCritic::action_gradient: daction is ", daction.rows(), "x", daction.cols(), ", expected ", action_dim_, "x", batch);
  input_gradient<T>(net_, pass.ws, dq, daction, obs_dim_);
}

template <typename T>
RLREPRO_INLINE_COPIES void QCritic<T>::gather_columns(const Pass& from, const int* cols, int n, Pass& to) const {
  if (n <= 0 || n > to.ws.max_batch)
    fail("QCritic::gather_columns: ", n, " columns outside the pass's 1..", to.ws.max_batch);
  if (to.ws.outputs.size() != from.ws.outputs.size()) fail("QCritic::gather_columns: passes of different networks");
  const auto copy_column = [](const nn::Mat<T>& src, int from_col, nn::Mat<T>& dst, int to_col) {
    const Eigen::Index rows = src.rows();
    copy_values(src.data() + Eigen::Index(from_col) * rows, rows, dst.data() + Eigen::Index(to_col) * rows);
  };
  for (int j = 0; j < n; ++j) {
    if (cols[j] < 0 || cols[j] >= from.batch)
      fail("QCritic::gather_columns: column ", cols[j], " outside the batch of ", from.batch);
    copy_column(from.ws.input, cols[j], to.ws.input, j);
    for (size_t k = 0; k < from.ws.outputs.size(); ++k) copy_column(from.ws.outputs[k], cols[j], to.ws.outputs[k], j);
  }
  to.ws.batch = n;
  to.batch = n;
}

template class QCritic<float>;
template class QCritic<double>;

}  // namespace rlrepro::algos
