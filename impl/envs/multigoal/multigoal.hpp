#pragma once
// The two 2-D multi-goal worlds of the SPAC paper (Fig. 1).
//
// MultiGoal-v0 (Fig. 1a/b) is soft Q-learning's MultiGoalEnv (haarnoja/softqlearning,
// softqlearning/environments/multigoal.py), rule for rule:
//   state = position in [-7, 7]^2; action = velocity, clipped to [-1, 1]^2; s' = clip(s + a, -7, 7)
//   (PointDynamics with sigma = 0: no transition noise);
//   reward = -actuation_cost_coeff ||a||^2 - distance_cost_coeff min_g ||s' - g||^2
//            (+ goal_reward when min_g ||s' - g|| < 1, which also terminates the episode);
//   the cost uses the clipped action and the clipped next position, as the source does;
//   goals (5, 0), (-5, 0), (0, 5), (0, -5); start ~ N(0, (0.1 s)^2 I) clipped to the box,
//   s = reset_noise_scale (1 = the source's init_sigma 0.1); 30-step episodes (the source's
//   max_path_length in its multigoal example), reported as truncation.
//   Defaults are the source's constructor defaults: actuation_cost_coeff 30, distance_cost_coeff 1,
//   goal_reward 10. (SPAC's Fig. 1a caption names only two of the goals; the text says the env is
//   the same as soft Q-learning's, which has four, so four are used.)
//
// MultiGoalRepulsive-v0 (Fig. 1c/d): the same rules with goals (2, 0), (0, -2) and an extra term
// for the repulsive points (-1, 0), (0, 1). The paper says only that it is "negatively
// proportional to the distance from the agent to the closest repulsive point". Read literally
// (-c d) it would reward approaching the points, the opposite of repulsion, so it is read as
// "inversely proportional" and entered as a penalty:
//   reward_repulsive = -repulsive_coeff / max(d_min(s'), repulsive_min_distance),
// with d_min the distance of s' to the closest repulsive point; repulsive_coeff (default 1) is the
// coefficient, repulsive_min_distance (default 0.1) caps the penalty at -10 repulsive_coeff so the
// reward stays finite on the points themselves. Everything else as MultiGoal-v0.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rng.hpp"
#include "envs/env.hpp"

namespace rlrepro {

struct MultiGoalConfig {
  std::string name;
  std::vector<Eigen::Vector2d> goals;
  std::vector<Eigen::Vector2d> repulsive_points;  // empty: no repulsive term
};

MultiGoalConfig multigoal_config();            // MultiGoal-v0
MultiGoalConfig multigoal_repulsive_config();  // MultiGoalRepulsive-v0

// The state-dependent part of the reward at a position (no action cost).
struct MultiGoalStateReward {
  double distance = 0;   // -distance_cost_coeff min_g ||s - g||^2
  double repulsive = 0;  // 0 in MultiGoal-v0
  double goal = 0;       // goal_reward inside a goal, else 0
  double total() const { return distance + repulsive + goal; }
};

class MultiGoalEnv final : public Env {
 public:
  static constexpr double kBound = 7.0, kVelBound = 1.0, kGoalThreshold = 1.0, kInitSigma = 0.1;

  MultiGoalEnv(MultiGoalConfig config, const EnvOptions& opts);

  const std::string& name() const override { return config_.name; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return act_space_; }
  const Vec& reset(uint64_t seed) override;
  const Vec& reset() override;
  StepResult step(const Vec& action) override;
  double dt() const override { return 1.0; }
  int max_episode_steps() const override { return max_steps_; }
  int episode_step() const override { return steps_; }
  Image render(int width, int height) override;
  std::string save_state() const override;
  void load_state(const std::string& bytes) override;

  MultiGoalStateReward state_reward(const Eigen::Vector2d& pos) const;
  double min_goal_distance(const Eigen::Vector2d& pos) const;
  const MultiGoalConfig& config() const { return config_; }
  Eigen::Vector2d position() const { return pos_; }
  void set_position(const Eigen::Vector2d& p);

 private:
  void build_obs();

  MultiGoalConfig config_;
  Space obs_space_, act_space_;
  double goal_reward_, actuation_cost_, distance_cost_, noise_scale_;
  double repulsive_coeff_ = 0, repulsive_min_distance_ = 0;
  int max_steps_;
  Rng rng_;
  Eigen::Vector2d pos_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path_;  // this episode's positions, for render()
  int steps_ = 0;
  bool terminated_ = false, truncated_ = false;
  Vec obs_ = Vec::Zero(2);
  StepInfo info_;
};

// The SPAC Fig. 1 reward map: the state reward on a grid x_i = -range + 2 range i / (grid - 1)
// (same for y), as CSV with columns x,y,reward_distance,reward_repulsive,reward_goal,state_reward
// (state_reward = the sum of the three; the action cost is left out because it does not depend on
// the state). Rows run over x fastest, then y.
std::string multigoal_reward_map_csv(const MultiGoalEnv& env, int grid, double range);

}  // namespace rlrepro
