// Hopper-v4: ENV-SPECS.md A1, B. The planar-walker step, with Hopper's extra health bound on every
// joint position after the torso's and every velocity.
#include <limits>

#include "envs/mujoco/mujoco_envs.hpp"
#include "envs/mujoco/planar_walker.hpp"

namespace rlrepro {

namespace {

class HopperEnv final : public PlanarWalkerEnv {
 public:
  explicit HopperEnv(const EnvOptions& opts)
      : PlanarWalkerEnv({"Hopper-v4", "hopper.xml", 4, false, 5e-3, {1, 3.0, 90.0, -10.0, 0.9}}, opts,
                        {0.7, std::numeric_limits<double>::infinity(), -0.2, 0.2, 11}) {
    state_min_ = opts.get("healthy_state_range_min", -100.0);
    state_max_ = opts.get("healthy_state_range_max", 100.0);
    check_range(name(), "healthy_state_range", state_min_, state_max_);
    finish_walker_setup(opts);
  }

 private:
  bool is_healthy() const override {
    const double* q = data_->qpos;
    const double* v = data_->qvel;
    auto in_state_range = [&](double x) { return state_min_ < x && x < state_max_; };  // NaN fails
    for (int i = 2; i < model_->nq; ++i)
      if (!in_state_range(q[i])) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!in_state_range(v[i])) return false;
    return torso_healthy();
  }

  double state_min_, state_max_;
};

}  // namespace

std::unique_ptr<Env> make_hopper_v4(const EnvOptions& opts) { return std::make_unique<HopperEnv>(opts); }

}  // namespace rlrepro
