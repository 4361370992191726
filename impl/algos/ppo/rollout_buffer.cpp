#include "algos/ppo/rollout_buffer.hpp"

#include <span>

#include "algos/gae.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

template <typename T>
RolloutBuffer<T>::RolloutBuffer(int capacity, int obs_dim, int action_rows)
    : obs(nn::Mat<T>::Zero(obs_dim, capacity)), actions(nn::Mat<T>::Zero(action_rows, capacity)),
      logp(nn::Vec<T>::Zero(capacity)), values(nn::Vec<T>::Zero(capacity)), rewards(nn::Vec<T>::Zero(capacity)),
      next_values(nn::Vec<T>::Zero(capacity)), advantages(nn::Vec<T>::Zero(capacity)),
      returns(nn::Vec<T>::Zero(capacity)), terminated(Eigen::Matrix<uint8_t, Eigen::Dynamic, 1>::Zero(capacity)),
      truncated(Eigen::Matrix<uint8_t, Eigen::Dynamic, 1>::Zero(capacity)) {}

template <typename T>
void RolloutBuffer<T>::add(const Eigen::Ref<const nn::Vec<T>>& o, const Eigen::Ref<const nn::Vec<T>>& a, T lp, T v,
                           T r, bool term, bool trunc, T next_value) {
  if (full()) fail("ppo rollout: add() on a full buffer of ", capacity(), " steps (update() was not called)");
  const int t = size_++;
  obs.col(t) = o;
  actions.col(t) = a;
  logp[t] = lp;
  values[t] = v;
  rewards[t] = r;
  terminated[t] = term ? 1 : 0;
  truncated[t] = trunc ? 1 : 0;
  next_values[t] = (trunc && !term) ? next_value : T(0);
}

template <typename T>
void RolloutBuffer<T>::finish(T gamma, T lambda) {
  if (!full()) fail("ppo rollout: finish() on ", size_, " of ", capacity(), " steps");
  const int n = capacity();
  for (int t = 0; t + 1 < n; ++t)
    if (!terminated[t] && !truncated[t]) next_values[t] = values[t + 1];
  const auto span = [n](const auto& v) { return std::span<const typename std::decay_t<decltype(v)>::Scalar>(v.data(), size_t(n)); };
  compute_gae<T>(span(rewards), span(values), span(next_values), span(terminated), span(truncated), gamma, lambda,
                 std::span<T>(advantages.data(), size_t(n)), std::span<T>(returns.data(), size_t(n)));
}

template <typename T>
void RolloutBuffer<T>::save(ArchiveWriter& w, const std::string& p) const {
  const int64_t n = capacity();
  w.put_i64(p + ".size", size_);
  w.put_array(p + ".obs", obs.data(), {n, obs.rows()});
  w.put_array(p + ".actions", actions.data(), {n, actions.rows()});
  w.put_array(p + ".logp", logp.data(), {n});
  w.put_array(p + ".values", values.data(), {n});
  w.put_array(p + ".rewards", rewards.data(), {n});
  w.put_array(p + ".next_values", next_values.data(), {n});
  w.put_array(p + ".advantages", advantages.data(), {n});
  w.put_array(p + ".returns", returns.data(), {n});
  w.put_array(p + ".terminated", terminated.data(), {n});
  w.put_array(p + ".truncated", truncated.data(), {n});
}

template <typename T>
void RolloutBuffer<T>::load(const ArchiveReader& r, const std::string& p) {
  const int64_t n = capacity();
  const int64_t size = r.get_i64(p + ".size");
  if (size < 0 || size > n) fail(r.source_name(), ": ", p, ".size = ", size, " outside [0, ", n, "]");
  r.get_array(p + ".obs", obs.data(), {n, obs.rows()});
  r.get_array(p + ".actions", actions.data(), {n, actions.rows()});
  r.get_array(p + ".logp", logp.data(), {n});
  r.get_array(p + ".values", values.data(), {n});
  r.get_array(p + ".rewards", rewards.data(), {n});
  r.get_array(p + ".next_values", next_values.data(), {n});
  r.get_array(p + ".advantages", advantages.data(), {n});
  r.get_array(p + ".returns", returns.data(), {n});
  r.get_array(p + ".terminated", terminated.data(), {n});
  r.get_array(p + ".truncated", truncated.data(), {n});
  size_ = static_cast<int>(size);
}

template class RolloutBuffer<float>;
template class RolloutBuffer<double>;

}  // namespace rlrepro::algos
