#include "algos/common/q_critic.hpp"

#include "algos/common/input_gradient.hpp"
#include "core/error.hpp"
#include "nn/init.hpp"

namespace rlrepro::algos {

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
  p.input = nn::Mat<T>::Zero(obs_dim_ + action_dim_, max_batch);
  return p;
}

template <typename T>
Eigen::Block<nn::Mat<T>> QCritic<T>::forward(const nn::ConstMatRef<T>& obs, const nn::ConstMatRef<T>& action,
                                             Pass& pass) const {
  const Eigen::Index batch = obs.cols();
  if (obs.rows() != obs_dim_ || action.rows() != action_dim_ || action.cols() != batch)
    fail("QCritic::forward: obs is ", obs.rows(), "x", obs.cols(), " and action ", action.rows(), "x", action.cols(),
         ", expected ", obs_dim_, "xB and ", action_dim_, "xB");
  if (batch <= 0 || batch > pass.input.cols())
    fail("QCritic::forward: batch ", batch, " outside the pass's 1..", pass.input.cols());
  pass.input.topLeftCorner(obs_dim_, batch) = obs;
  pass.input.block(obs_dim_, 0, action_dim_, batch) = action;
  pass.batch = static_cast<int>(batch);
  return net_.forward(pass.input.leftCols(batch), pass.ws);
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
void QCritic<T>::gather_columns(const Pass& from, const int* cols, int n, Pass& to) const {
  if (n <= 0 || n > to.input.cols()) fail("QCritic::gather_columns: ", n, " columns outside the pass's 1..", to.input.cols());
  if (to.ws.outputs.size() != from.ws.outputs.size()) fail("QCritic::gather_columns: passes of different networks");
  for (int j = 0; j < n; ++j) {
    if (cols[j] < 0 || cols[j] >= from.batch) fail("QCritic::gather_columns: column ", cols[j], " outside the batch of ", from.batch);
    to.input.col(j) = from.input.col(cols[j]);
    for (size_t k = 0; k < from.ws.outputs.size(); ++k) to.ws.outputs[k].col(j) = from.ws.outputs[k].col(cols[j]);
  }
  to.ws.input.leftCols(n) = to.input.leftCols(n);
  to.ws.batch = n;
  to.batch = n;
}

template class QCritic<float>;
template class QCritic<double>;

}  // namespace rlrepro::algos
