#pragma once
// The common machinery of the Gymnasium v4 MuJoCo envs (ENV-SPECS.md Part B): loading the embedded
// MJCF, the step (ctrl written unclipped, frame_skip mj_step calls, one mj_rnePostConstraint,
// derived arrays read lagged), reset (mj_resetData + noise + mj_forward), the 1000-step time limit,
// state save/load, rendering and the raw-simulator benchmark. Each env supplies its observation,
// reward and termination through three hooks.
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/rng.hpp"
#include "envs/env.hpp"
#include "render/mujoco_renderer.hpp"

namespace rlrepro {

struct MujocoEnvConfig {
  std::string name;          // "Hopper-v4"
  std::string asset;         // embedded file, "hopper.xml"
  int frame_skip = 1;
  // Gymnasium draws qpos noise from U(-s, s) and qvel noise from U(-s, s) or s * N(0, 1).
  bool normal_velocity_noise = false;
  double default_reset_noise_scale = 0.0;
  TrackingCamera camera;
};

class MujocoEnv : public Env {
 public:
  ~MujocoEnv() override;

  const std::string& name() const override { return config_.name; }
  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  double dt() const override { return model_->opt.timestep * config_.frame_skip; }
  int max_episode_steps() const override { return 1000; }
  int frame_skip() const override { return config_.frame_skip; }
  int episode_step() const override { return episode_step_; }
  std::string model_xml() const override { return xml_; }
  Image render(int width, int height) override;
  double bench_raw_steps_per_s(int steps) override;
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  // The simulator itself, for tests and tools that build states by hand. After editing qpos/qvel,
  // call mj_forward so that the next step's "before" quantities match the edited state.
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  double reset_noise_scale() const { return reset_noise_scale_; }

 protected:
  MujocoEnv(MujocoEnvConfig config, const EnvOptions& opts);
  // Called last by each env's constructor: sizes the observation and the info, and rejects options
  // that no one read.
  void finish_setup(const EnvOptions& opts, int observation_dim, const std::vector<std::string>& info_names);

  // Hooks. before_step reads the "before" quantity from the state as it stands (lagged arrays);
  // after_step fills obs_ and info_ from the post-step state and returns reward and termination.
  virtual void before_step() = 0;
  virtual void after_step(const Vec& action, double& reward, bool& terminated) = 0;
  virtual void write_observation() = 0;

  void set_info(size_t index, double value) { info_[index].second = value; }
  static double read_flag(const EnvOptions& opts, const std::string& env, const std::string& key, bool fallback);
  static void check_range(const std::string& env, const std::string& key, double lo, double hi);

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  Vec obs_;
  StepInfo info_;

 private:
  void validate_action(const Vec& action) const;

  MujocoEnvConfig config_;
  std::string xml_;
  Space observation_space_, action_space_;
  double reset_noise_scale_ = 0.0;
  Rng rng_;
  int episode_step_ = 0;
  bool has_reset_ = false;
  std::unique_ptr<MujocoRenderer> renderer_;
};

// Clipping that leaves NaN unchanged, as numpy.clip does.
inline double clip_keep_nan(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace rlrepro
