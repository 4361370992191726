#include "algos/dqn/q_network.hpp"

#include "core/error.hpp"
#include "nn/dueling.hpp"
#include "nn/init.hpp"

namespace rlrepro::algos {

namespace {

template <typename T>
nn::Sequential<T> build(const QNetworkSpec& s) {
  if (s.n_actions <= 0) fail("dqn: the action space has ", s.n_actions, " actions; need a Discrete space with n >= 1");
  const int head = s.dueling ? 1 + s.n_actions : s.n_actions;
  if (s.image()) {
    nn::Conv2dSpec conv;
    conv.in_channels = s.obs_shape[0];
    conv.in_height = s.obs_shape[1];
    conv.in_width = s.obs_shape[2];
    conv.out_channels = s.conv_channels;
    conv.kernel = s.conv_kernel;
    conv.validate();
    return nn::make_conv_net<T>(conv, s.hidden, head);
  }
  int dim = 1;
  for (int d : s.obs_shape) dim *= d;
  if (dim <= 0) fail("dqn: observation of ", dim, " entries");
  return nn::make_mlp<T>(dim, s.hidden, head);
}

}  // namespace

template <typename T>
QNetwork<T>::QNetwork(const QNetworkSpec& spec) : spec_(spec), net_(build<T>(spec)) {}

template <typename T>
void QNetwork<T>::init(Rng& rng) {
  nn::init_pytorch_default(net_, rng);
}

template <typename T>
typename QNetwork<T>::Pass QNetwork<T>::make_pass(int max_batch) const {
  Pass p;
  p.ws = net_.make_workspace(max_batch);
  p.head = nn::Mat<T>::Zero(net_.output_dim(), max_batch);
  p.q = nn::Mat<T>::Zero(spec_.n_actions, max_batch);
  p.dhead = nn::Mat<T>::Zero(net_.output_dim(), max_batch);
  return p;
}

template <typename T>
nn::MatRef<T> QNetwork<T>::forward(const nn::ConstMatRef<T>& x, Pass& p) const {
  const Eigen::Index B = x.cols();
  if (B > p.q.cols()) fail("dqn: batch of ", B, " columns exceeds the pass's maximum ", p.q.cols());
  p.head.leftCols(B) = net_.forward(x, p.ws);
  if (spec_.dueling) {
    const Eigen::Index nA = spec_.n_actions;
    nn::dueling_forward<T>(p.head.topRows(1).leftCols(B), p.head.bottomRows(nA).leftCols(B), nn::DuelingMode::Mean,
                           p.q.leftCols(B));
  } else {
    p.q.leftCols(B) = p.head.leftCols(B);
  }
  return p.q.leftCols(B);
}

template <typename T>
void QNetwork<T>::backward(Pass& p, const nn::ConstMatRef<T>& dq) {
  const Eigen::Index B = p.ws.batch;
  if (dq.rows() != spec_.n_actions || dq.cols() != B)
    fail("dqn: dQ is ", dq.rows(), "x", dq.cols(), ", expected ", spec_.n_actions, "x", B);
  if (spec_.dueling) {
    const Eigen::Index nA = spec_.n_actions;
    nn::dueling_backward<T>(p.head.bottomRows(nA).leftCols(B), dq, nn::DuelingMode::Mean,
                            p.dhead.topRows(1).leftCols(B), p.dhead.bottomRows(nA).leftCols(B));
    net_.backward(p.ws, p.dhead.leftCols(B));
  } else {
    net_.backward(p.ws, dq);
  }
}

template class QNetwork<float>;
template class QNetwork<double>;

}  // namespace rlrepro::algos
