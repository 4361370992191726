#include "algos/common/state_value.hpp"

#include "algos/common/finite.hpp"
#include "nn/init.hpp"
#include "optim/target_update.hpp"

namespace rlrepro::algos {

template <typename T>
StateValue<T>::StateValue(int obs_dim, const std::vector<int>& hidden, double lr, int max_batch, Rng& init_rng)
    : v_(nn::make_mlp<T>(obs_dim, hidden, 1, nn::Activation::ReLU)) {
  nn::init_pytorch_default(v_, init_rng);
  v_target_ = v_;
  opt_ = optim::Adam<T>(v_.param_count(), optim::AdamConfig{.lr = lr});
  ws_ = v_.make_workspace(max_batch);
  target_ws_ = v_target_.make_workspace(max_batch);
  values_ = grad_ = nn::RowVec<T>::Zero(max_batch);
}

template <typename T>
Eigen::Block<nn::Mat<T>> StateValue<T>::bootstrap(const nn::ConstMatRef<T>& next_obs) {
  return v_target_.forward(next_obs, target_ws_);
}

template <typename T>
void StateValue<T>::step() {
  opt_.step(v_.params(), v_.grads());
}

template <typename T>
void StateValue<T>::soft_update_target(double tau) {
  optim::soft_update(v_target_.params(), v_.params(), tau);
}

template <typename T>
void StateValue<T>::check_parameters() const {
  require_all_finite(v_.params(), "value network parameters");
}

template <typename T>
void StateValue<T>::add_cost(int B, UpdateCost& c) const {
  add_forward(v_, B, c);
  add_backward(v_, B, true, 0, c);
  add_forward(v_target_, B, c);
}

template <typename T>
void StateValue<T>::save(ArchiveWriter& w, const std::string& p) const {
  v_.save(w, p + "v.");
  v_target_.save(w, p + "v_target.");
  opt_.save(w, p + "v_opt");
}

template <typename T>
void StateValue<T>::load(const ArchiveReader& r, const std::string& p) {
  v_.load(r, p + "v.");
  v_target_.load(r, p + "v_target.");
  opt_.load(r, p + "v_opt");
}

template class StateValue<float>;
template class StateValue<double>;

}  // namespace rlrepro::algos
