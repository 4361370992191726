#include "envs/env.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace rlrepro {

int Space::flat_dim() const {
  if (kind == Kind::Discrete) return 1;
  int d = 1;
  for (int s : shape) d *= s;
  return d;
}

Space Space::box(Vec low, Vec high) {
  if (low.size() != high.size()) fail("Space::box: low and high differ in size");
  Space s;
  s.kind = Kind::Box;
  s.shape = {static_cast<int>(low.size())};
  s.low = std::move(low);
  s.high = std::move(high);
  return s;
}

Space Space::box(std::vector<int> shape, double low, double high) {
  Space s;
  s.kind = Kind::Box;
  s.shape = std::move(shape);
  s.low = Vec::Constant(s.flat_dim(), low);
  s.high = Vec::Constant(s.flat_dim(), high);
  return s;
}

Space Space::discrete(int n) {
  if (n <= 0) fail("Space::discrete: n must be positive");
  Space s;
  s.kind = Kind::Discrete;
  s.n = n;
  return s;
}

Image Env::render(int, int) { fail("environment ", name(), " cannot render"); }

double EnvOptions::get(const std::string& key, double fallback) const {
  auto it = values_.find(key);
  used_[key] = true;
  return it == values_.end() ? fallback : it->second;
}

void EnvOptions::check_all_used(const std::string& env_name) const {
  std::vector<std::string> unknown;
  for (const auto& [k, v] : values_)
    if (!used_.count(k)) unknown.push_back(k);
  if (!unknown.empty()) fail("environment ", env_name, " has no option(s): ", join(unknown));
}

void sample_uniform_action(const Space& space, Rng& rng, Vec& action) {
  if (space.is_discrete()) {
    action.resize(1);
    action[0] = static_cast<double>(rng.uniform_int(static_cast<uint64_t>(space.n)));
    return;
  }
  action.resize(space.flat_dim());
  for (int i = 0; i < action.size(); ++i) {
    if (!std::isfinite(space.low[i]) || !std::isfinite(space.high[i]))
      fail("cannot sample a uniform action: action bound ", i, " is not finite");
    action[i] = rng.uniform(space.low[i], space.high[i]);
  }
}

}  // namespace rlrepro
