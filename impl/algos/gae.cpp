#include "algos/gae.hpp"

#include "core/error.hpp"

namespace rlrepro::algos {

template <typename T>
void compute_gae(std::span<const T> rewards, std::span<const T> values, std::span<const T> next_values,
                 std::span<const uint8_t> terminated, std::span<const uint8_t> truncated, T gamma, T lambda,
                 std::span<T> advantages, std::span<T> returns) {
  const size_t n = rewards.size();
  if (values.size() != n || next_values.size() != n || terminated.size() != n || truncated.size() != n ||
      advantages.size() != n || returns.size() != n)
    fail("GAE: every sequence must have the rollout length ", n, " (values ", values.size(), ", next_values ",
         next_values.size(), ", terminated ", terminated.size(), ", truncated ", truncated.size(), ", advantages ",
         advantages.size(), ", returns ", returns.size(), ")");
  if (!(gamma >= T(0) && gamma <= T(1))) fail("GAE: gamma must lie in [0, 1], got ", gamma);
  if (!(lambda >= T(0) && lambda <= T(1))) fail("GAE: lambda must lie in [0, 1], got ", lambda);
  T next_advantage = T(0);
  for (size_t i = n; i-- > 0;) {
    const T bootstrap = terminated[i] ? T(0) : gamma * next_values[i];
    const T delta = rewards[i] + bootstrap - values[i];
    const bool done = terminated[i] || truncated[i];
    next_advantage = delta + (done ? T(0) : gamma * lambda * next_advantage);
    advantages[i] = next_advantage;
    returns[i] = next_advantage + values[i];
  }
}

template void compute_gae<float>(std::span<const float>, std::span<const float>, std::span<const float>,
                                 std::span<const uint8_t>, std::span<const uint8_t>, float, float, std::span<float>,
                                 std::span<float>);
template void compute_gae<double>(std::span<const double>, std::span<const double>, std::span<const double>,
                                  std::span<const uint8_t>, std::span<const uint8_t>, double, double,
                                  std::span<double>, std::span<double>);

}  // namespace rlrepro::algos
