#include "envs/multigoal/multigoal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/number_text.hpp"
#include "envs/classic/action_check.hpp"
#include "envs/classic/draw.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

MultiGoalConfig multigoal_config() {
  return {"MultiGoal-v0", {{5, 0}, {-5, 0}, {0, 5}, {0, -5}}, {}};
}

MultiGoalConfig multigoal_repulsive_config() {
  return {"MultiGoalRepulsive-v0", {{2, 0}, {0, -2}}, {{-1, 0}, {0, 1}}};
}

MultiGoalEnv::MultiGoalEnv(MultiGoalConfig config, const EnvOptions& opts)
    : config_(std::move(config)),
      goal_reward_(opts.get("goal_reward", 10.0)),
      actuation_cost_(opts.get("actuation_cost_coeff", 30.0)),
      distance_cost_(opts.get("distance_cost_coeff", 1.0)),
      noise_scale_(opts.get("reset_noise_scale", 1.0)),
      max_steps_(static_cast<int>(opts.get("max_episode_steps", 30))) {
  if (!config_.repulsive_points.empty()) {
    repulsive_coeff_ = opts.get("repulsive_coeff", 1.0);
    repulsive_min_distance_ = opts.get("repulsive_min_distance", 0.1);
    if (!(repulsive_min_distance_ > 0))
      fail(config_.name, ": option repulsive_min_distance must be > 0, got ", repulsive_min_distance_);
  }
  opts.check_all_used(config_.name);
  if (!(noise_scale_ >= 0)) fail(config_.name, ": option reset_noise_scale must be >= 0, got ", noise_scale_);
  if (max_steps_ <= 0) fail(config_.name, ": option max_episode_steps must be positive");
  obs_space_ = Space::box(Vec::Constant(2, -kBound), Vec::Constant(2, kBound));
  act_space_ = Space::box(Vec::Constant(2, -kVelBound), Vec::Constant(2, kVelBound));
  info_ = {{"reward_action", 0.0}, {"reward_distance", 0.0}, {"reward_repulsive", 0.0}, {"reward_goal", 0.0}};
  reset(0);
}

double MultiGoalEnv::min_goal_distance(const Eigen::Vector2d& pos) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& g : config_.goals) d = std::min(d, (pos - g).norm());
  return d;
}

MultiGoalStateReward MultiGoalEnv::state_reward(const Eigen::Vector2d& pos) const {
  MultiGoalStateReward r;
  double min_sq = std::numeric_limits<double>::infinity();
  for (const auto& g : config_.goals) min_sq = std::min(min_sq, (pos - g).squaredNorm());
  r.distance = -distance_cost_ * min_sq;
  if (!config_.repulsive_points.empty()) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& p : config_.repulsive_points) d = std::min(d, (pos - p).norm());
    r.repulsive = -repulsive_coeff_ / std::max(d, repulsive_min_distance_);
  }
  // The source compares the norm (not its square) with the threshold, strictly.
  if (min_goal_distance(pos) < kGoalThreshold) r.goal = goal_reward_;
  return r;
}

void MultiGoalEnv::build_obs() { obs_ = pos_; }

const Vec& MultiGoalEnv::reset(uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

const Vec& MultiGoalEnv::reset() {
  for (int i = 0; i < 2; ++i) pos_[i] = std::clamp(kInitSigma * noise_scale_ * rng_.normal(), -kBound, kBound);
  steps_ = 0;
  terminated_ = truncated_ = false;
  path_.assign(1, pos_);
  build_obs();
  return obs_;
}

StepResult MultiGoalEnv::step(const Vec& action) {
  check_episode_running(config_.name, steps_ + 1, terminated_, truncated_);
  check_box_action(config_.name, steps_ + 1, action, 2);
  Eigen::Vector2d a(std::clamp(action[0], -kVelBound, kVelBound), std::clamp(action[1], -kVelBound, kVelBound));
  for (int i = 0; i < 2; ++i) pos_[i] = std::clamp(pos_[i] + a[i], -kBound, kBound);
  const MultiGoalStateReward sr = state_reward(pos_);
  const double action_reward = -actuation_cost_ * a.squaredNorm();
  info_[0].second = action_reward;
  info_[1].second = sr.distance;
  info_[2].second = sr.repulsive;
  info_[3].second = sr.goal;
  // Same order of additions as the source: -(action_cost + goal_cost), then the goal bonus.
  const double reward = (action_reward + sr.distance + sr.repulsive) + sr.goal;
  terminated_ = min_goal_distance(pos_) < kGoalThreshold;
  ++steps_;
  truncated_ = steps_ >= max_steps_;
  path_.push_back(pos_);
  build_obs();
  return {obs_, reward, terminated_, truncated_, info_};
}

void MultiGoalEnv::set_position(const Eigen::Vector2d& p) {
  pos_ = p;
  build_obs();
}

Image MultiGoalEnv::render(int width, int height) {
  Image img(width, height);
  draw::fill(img, {255, 255, 255});
  const double s = std::min(width, height) / (2 * kBound);
  auto px = [&](const Eigen::Vector2d& p) { return Eigen::Vector2d(width / 2.0 + p[0] * s, height / 2.0 - p[1] * s); };
  for (const auto& g : config_.goals) {
    const auto q = px(g);
    draw::fill_disc(img, q[0], q[1], kGoalThreshold * s, {255, 200, 200});
    draw::fill_disc(img, q[0], q[1], 0.15 * s, {220, 30, 30});
  }
  for (const auto& r : config_.repulsive_points) {
    const auto q = px(r);
    draw::fill_disc(img, q[0], q[1], 0.15 * s, {30, 30, 220});
  }
  for (size_t i = 1; i < path_.size(); ++i) {
    const auto a = px(path_[i - 1]), b = px(path_[i]);
    draw::thick_line(img, a[0], a[1], b[0], b[1], std::max(1.0, 0.05 * s), {60, 60, 60});
  }
  const auto q = px(pos_);
  draw::fill_disc(img, q[0], q[1], 0.2 * s, {0, 0, 0});
  return img;
}

std::string MultiGoalEnv::save_state() const {
  StateWriter w(config_.name);
  w.put(pos_[0]);
  w.put(pos_[1]);
  w.put(steps_);
  w.put(terminated_);
  w.put(truncated_);
  w.put_rng(rng_);
  w.put<uint64_t>(path_.size());
  for (const auto& p : path_) w.put(std::array<double, 2>{p[0], p[1]});
  return w.bytes();
}

void MultiGoalEnv::load_state(const std::string& bytes) {
  StateReader r(bytes, config_.name);
  pos_[0] = r.get<double>();
  pos_[1] = r.get<double>();
  steps_ = r.get<int>();
  terminated_ = r.get<bool>();
  truncated_ = r.get<bool>();
  r.get_rng(rng_);
  const auto n = r.get<uint64_t>();
  if (n > bytes.size()) fail("load_state: state blob is corrupt");
  path_.clear();
  for (uint64_t i = 0; i < n; ++i) {
    const auto p = r.get<std::array<double, 2>>();
    path_.emplace_back(p[0], p[1]);
  }
  r.expect_end();
  build_obs();
}

std::string multigoal_reward_map_csv(const MultiGoalEnv& env, int grid, double range) {
  if (grid < 2) fail("reward map: --grid must be at least 2, got ", grid);
  if (!(range > 0)) fail("reward map: --range must be positive, got ", range);
  std::string out = "x,y,reward_distance,reward_repulsive,reward_goal,state_reward\n";
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      const Eigen::Vector2d p(-range + 2 * range * i / (grid - 1), -range + 2 * range * j / (grid - 1));
      const auto r = env.state_reward(p);
      for (const double v : {p[0], p[1], r.distance, r.repulsive, r.goal, r.total()}) {
        out += number_text_17g(v);
        out += ',';
      }
      out.back() = '\n';
    }
  return out;
}

}  // namespace rlrepro
