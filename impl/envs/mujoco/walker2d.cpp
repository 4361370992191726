// Walker2d-v4: ENV-SPECS.md A2, B. The planar-walker step with the torso bounds only.
#include "envs/mujoco/mujoco_envs.hpp"
#include "envs/mujoco/planar_walker.hpp"

namespace rlrepro {

namespace {

class Walker2dEnv final : public PlanarWalkerEnv {
 public:
  explicit Walker2dEnv(const EnvOptions& opts)
      : PlanarWalkerEnv({"Walker2d-v4", "walker2d.xml", 4, false, 5e-3, {1, 3.0, 90.0, -10.0, 0.9}}, opts,
                        {0.8, 2.0, -1.0, 1.0, 17}) {
    finish_walker_setup(opts);
  }
};

}  // namespace

std::unique_ptr<Env> make_walker2d_v4(const EnvOptions& opts) { return std::make_unique<Walker2dEnv>(opts); }

}  // namespace rlrepro
