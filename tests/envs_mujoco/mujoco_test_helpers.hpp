#pragma once
// Shared helpers for the MuJoCo env tests: typed access to the simulator behind an Env.
#include <memory>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "envs/mujoco/mujoco_env.hpp"
#include "envs/registry.hpp"

namespace rlrepro::test {

inline std::unique_ptr<MujocoEnv> make_mujoco(const std::string& name, const EnvOptions& opts = {}) {
  std::unique_ptr<Env> env = make_env(name, opts);
  auto* mj = dynamic_cast<MujocoEnv*>(env.get());
  if (!mj) throw std::runtime_error(name + " is not a MujocoEnv");
  env.release();
  return std::unique_ptr<MujocoEnv>(mj);
}

inline EnvOptions no_noise() { return EnvOptions({{"reset_noise_scale", 0.0}}); }

inline Vec uniform_action(const Env& env, Rng& rng) {
  const Space& a = env.action_space();
  Vec v(a.flat_dim());
  for (int i = 0; i < v.size(); ++i) v[i] = rng.uniform(a.low[i], a.high[i]);
  return v;
}

inline double info_value(const StepInfo& info, const std::string& key) {
  for (const auto& [k, v] : info)
    if (k == key) return v;
  throw std::runtime_error("no info entry " + key);
}

inline const char* kAllMujocoEnvs[] = {"Hopper-v4", "HalfCheetah-v4", "Ant-v4", "Walker2d-v4", "Swimmer-v4",
                                        "Humanoid-v4", "InvertedPendulum-v4", "InvertedDoublePendulum-v4"};

}  // namespace rlrepro::test
