#include "envs/mujoco/mujoco_envs.hpp"
#include "envs/registry.hpp"

namespace rlrepro {

void register_mujoco_envs(EnvRegistry& reg) {
  auto add = [&](const char* name, const char* description, EnvFactory make) {
    reg.add({name, "mujoco", description, std::move(make)});
  };
  add("Hopper-v4", "one-legged hopper, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_hopper_v4);
  add("HalfCheetah-v4", "planar cheetah runner, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_half_cheetah_v4);
  add("Ant-v4", "four-legged ant (option use_contact_forces), Gymnasium v4 semantics (MuJoCo 2.2.2)", make_ant_v4);
  add("Walker2d-v4", "planar biped walker, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_walker2d_v4);
  add("Swimmer-v4", "three-link swimmer in viscous fluid, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_swimmer_v4);
  add("Humanoid-v4", "3D humanoid runner, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_humanoid_v4);
  add("InvertedPendulum-v4", "cart-pole balancing, Gymnasium v4 semantics (MuJoCo 2.2.2)", make_inverted_pendulum_v4);
  add("InvertedDoublePendulum-v4", "cart with a double pendulum, Gymnasium v4 semantics (MuJoCo 2.2.2)",
      make_inverted_double_pendulum_v4);
}

}  // namespace rlrepro
