#include "envs/wrappers/clip_reward.hpp"

namespace rlrepro {

StepResult ClipReward::step(const Vec& action) {
  const StepResult r = inner_->step(action);
  info_ = r.info;
  info_.emplace_back("unclipped_reward", r.reward);
  const double clipped = r.reward > 0 ? 1.0 : (r.reward < 0 ? -1.0 : 0.0);
  return {r.obs, clipped, r.terminated, r.truncated, info_};
}

}  // namespace rlrepro
