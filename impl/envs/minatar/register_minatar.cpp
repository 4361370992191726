#include <memory>

#include "envs/minatar/boxing.hpp"
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/pong.hpp"
#include "envs/registry.hpp"

namespace rlrepro {

void register_minatar_envs(EnvRegistry& reg) {
  reg.add({"MinAtar-Breakout-v0", "minatar", "MinAtar Breakout (10x10x4 boolean grid, sticky actions 0.1)",
           [](const EnvOptions& o) { return std::make_unique<BreakoutEnv>(o); }});
  reg.add({"MinAtar-Pong-v0", "minatar", "MinAtar-style Pong against a scripted opponent, first to 11 points",
           [](const EnvOptions& o) { return std::make_unique<PongEnv>(o); }});
  reg.add({"MinAtar-Boxing-v0", "minatar", "MinAtar-style Boxing against a scripted boxer, 200-step round",
           [](const EnvOptions& o) { return std::make_unique<BoxingEnv>(o); }});
}

}  // namespace rlrepro
