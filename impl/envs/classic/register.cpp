#include "envs/registry.hpp"

namespace rlrepro {

void register_classic_envs(EnvRegistry& /*reg*/) {}

}  // namespace rlrepro
