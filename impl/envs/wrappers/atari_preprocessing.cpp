#include "envs/wrappers/atari_preprocessing.hpp"

#include "envs/wrappers/clip_reward.hpp"
#include "envs/wrappers/episodic_life.hpp"
#include "envs/wrappers/frame_stack.hpp"
#include "envs/wrappers/noop_reset.hpp"
#include "envs/wrappers/sticky_actions.hpp"

namespace rlrepro {

namespace {
// Whether the env reports lives: one step of a scratch copy of its state, restored afterwards.
bool reports_lives(Env& env) {
  const std::string saved = env.save_state();
  const StepResult r = env.step(noop_action(env));
  const bool has = find_info(r.info, "lives") != nullptr;
  env.load_state(saved);
  return has;
}
}  // namespace

std::unique_ptr<Env> wrap_atari_preprocessing(std::unique_ptr<Env> env, const AtariPreprocessingOptions& opts) {
  if (opts.sticky_action_prob > 0) env = std::make_unique<StickyActions>(std::move(env), opts.sticky_action_prob);
  if (opts.noop_max > 0) env = std::make_unique<NoopReset>(std::move(env), opts.noop_max);
  if (opts.episodic_life && reports_lives(*env)) env = std::make_unique<EpisodicLife>(std::move(env));
  if (opts.clip_rewards) env = std::make_unique<ClipReward>(std::move(env));
  if (opts.frame_stack > 1) env = std::make_unique<FrameStack>(std::move(env), opts.frame_stack);
  return env;
}

}  // namespace rlrepro
