#include "algos/common/deterministic_actor.hpp"

#include <variant>

#include "core/error.hpp"
#include "nn/init.hpp"

namespace rlrepro::algos {

template <typename T>
void init_last_linear_uniform(nn::Sequential<T>& net, double bound, Rng& rng) {
  if (!(bound > 0)) fail("init_last_linear_uniform: bound must be positive, got ", bound);
  for (size_t i = net.layer_count(); i-- > 0;) {
    if (auto* l = std::get_if<nn::Linear<T>>(&net.layer(i))) {
      for (Eigen::Index r = 0; r < l->weight.rows(); ++r)
        for (Eigen::Index c = 0; c < l->weight.cols(); ++c) l->weight(r, c) = T(rng.uniform(-bound, bound));
      for (Eigen::Index r = 0; r < l->bias.size(); ++r) l->bias(r) = T(rng.uniform(-bound, bound));
      return;
    }
  }
  fail("init_last_linear_uniform: the network has no Linear layer");
}

template <typename T>
DeterministicActor<T>::DeterministicActor(int obs_dim, int action_dim, const std::vector<int>& hidden,
                                          double final_layer_bound, Rng& init_rng)
    : net_(nn::make_mlp<T>(obs_dim, hidden, action_dim, nn::Activation::ReLU, nn::Activation::Tanh)) {
  if (obs_dim <= 0 || action_dim <= 0)
    fail("DeterministicActor: obs_dim and action_dim must be positive, got ", obs_dim, ", ", action_dim);
  nn::init_pytorch_default(net_, init_rng);
  if (final_layer_bound > 0) init_last_linear_uniform(net_, final_layer_bound, init_rng);
}

template void init_last_linear_uniform<float>(nn::Sequential<float>&, double, Rng&);
template void init_last_linear_uniform<double>(nn::Sequential<double>&, double, Rng&);
template class DeterministicActor<float>;
template class DeterministicActor<double>;

}  // namespace rlrepro::algos
