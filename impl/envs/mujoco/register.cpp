#include "envs/registry.hpp"

namespace rlrepro {

void register_mujoco_envs(EnvRegistry& /*reg*/) {}

}  // namespace rlrepro
