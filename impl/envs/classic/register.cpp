// The small envs' entries in the registry: classic control, the SPAC multi-goal worlds and the
// MinAtar-style games (registry.cpp calls only register_classic_envs for all of them).
#include <memory>

#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/multigoal/multigoal.hpp"
#include "envs/registry.hpp"

namespace rlrepro {

void register_minatar_envs(EnvRegistry& reg);  // impl/envs/minatar/register_minatar.cpp

void register_classic_envs(EnvRegistry& reg) {
  reg.add({"Pendulum-v1", "classic", "Gymnasium's torque-limited pendulum swing-up (g = 10), 200 steps",
           [](const EnvOptions& o) { return std::make_unique<PendulumEnv>(o); }});
  reg.add({"CartPole-v1", "classic", "Gymnasium's cart-pole balancing, Discrete(2), 500 steps",
           [](const EnvOptions& o) { return std::make_unique<CartPoleEnv>(o); }});
  reg.add({"MultiGoal-v0", "multigoal", "soft Q-learning's 2-D four-goal world (SPAC Fig. 1a/b), 30 steps",
           [](const EnvOptions& o) { return std::make_unique<MultiGoalEnv>(multigoal_config(), o); }});
  reg.add({"MultiGoalRepulsive-v0", "multigoal",
           "two goals and two repulsive points (SPAC Fig. 1c/d), 30 steps",
           [](const EnvOptions& o) { return std::make_unique<MultiGoalEnv>(multigoal_repulsive_config(), o); }});
  register_minatar_envs(reg);
}

}  // namespace rlrepro
