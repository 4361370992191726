#pragma once
// Base of the Env decorators (the Atari-style preprocessing): forwards everything to the wrapped
// env; a wrapper overrides what it changes. A wrapper's save_state holds the inner env's state
// followed by the wrapper's own, so nested wrappers continue bit-identically too.
#include <memory>

#include "envs/env.hpp"

namespace rlrepro {

class EnvWrapper : public Env {
 public:
  explicit EnvWrapper(std::unique_ptr<Env> inner);

  const std::string& name() const override { return inner_->name(); }
  const Space& observation_space() const override { return inner_->observation_space(); }
  const Space& action_space() const override { return inner_->action_space(); }
  const Vec& reset(uint64_t seed) override { return inner_->reset(seed); }
  const Vec& reset() override { return inner_->reset(); }
  StepResult step(const Vec& action) override { return inner_->step(action); }
  double dt() const override { return inner_->dt(); }
  int max_episode_steps() const override { return inner_->max_episode_steps(); }
  int frame_skip() const override { return inner_->frame_skip(); }
  int episode_step() const override { return inner_->episode_step(); }
  std::string model_xml() const override { return inner_->model_xml(); }
  Image render(int width, int height) override { return inner_->render(width, height); }
  double bench_raw_steps_per_s(int steps) override { return inner_->bench_raw_steps_per_s(steps); }
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  Env& inner() { return *inner_; }
  const Env& inner() const { return *inner_; }

 protected:
  // The wrapper's own state (empty by default), appended after the inner env's.
  virtual std::string save_own() const { return {}; }
  virtual void load_own(const std::string& /*bytes*/) {}

  std::unique_ptr<Env> inner_;
};

// The value of a named StepInfo entry, or nullptr.
const double* find_info(const StepInfo& info, const std::string& key);
// The action that does nothing: index 0 for a discrete env (MinAtar's and ALE's no-op), else
// the zero vector.
Vec noop_action(const Env& env);

}  // namespace rlrepro
