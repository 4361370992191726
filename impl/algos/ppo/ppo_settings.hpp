#pragma once
// PPO's hyperparameters. The defaults (registry name `ppo`) are the community MuJoCo configuration
// of the PPO authors' OpenAI Baselines ppo2 "mujoco" and Stable-Baselines3 PPO (SB3 v1.8+), which
// the EAC replication used: separate 64-64 Tanh policy and value MLPs, orthogonal init (gains
// sqrt(2) hidden, 0.01 policy head, 1 value head), log-std 0, 2048 steps, 10 epochs, minibatch 64,
// Adam lr 3e-4 eps 1e-5, gamma 0.99, lambda 0.95, clip 0.2 (Schulman et al. 2017, Table 3), no
// value clipping (SB3 clip_range_vf=None), vf_coef 0.5, ent_coef 0, per-minibatch advantage
// normalisation, global gradient clipping 0.5, and the RL Zoo / Baselines run_mujoco VecNormalize
// (observations AND rewards: running mean/var, clip 10). It is the configuration whose results the
// literature, and three of the four papers' baselines, can be compared with. A paper's own PPO (the
// D3QN/PPO/SAC study's 256-256, gamma 0.95, entropy 0.1, PyTorch init, no normalisation, for one)
// is a group in its reference/*.toml that sets every value it changes.
#include <cstdint>
#include <string>
#include <vector>

#include "core/param_set.hpp"

namespace rlrepro::algos {

struct PpoSettings {
  std::vector<int> hidden = {64, 64};      // policy and value MLPs alike (separate networks)
  std::string activation = "tanh";
  std::string init = "orthogonal";         // orthogonal (Baselines/SB3) | pytorch (nn.Linear default)
  double log_std_init = 0.0;
  int n_steps = 2048;                      // rollout length between updates
  int n_epochs = 10;
  int batch_size = 64;                     // minibatch
  double lr = 3e-4;
  double adam_eps = 1e-5;                  // SB3's ActorCriticPolicy sets 1e-5 for Adam
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip_range = 0.2;
  double clip_range_vf = 0.0;              // 0 = no value clipping (SB3 default; Baselines ppo2 clips)
  double ent_coef = 0.0;
  double vf_coef = 0.5;
  double max_grad_norm = 0.5;              // 0 = no clipping
  bool normalize_advantage = true;
  bool eval_sample = false;                // evaluation: the mean action (SB3) or a sample (nnabla-rl)
  bool normalize_obs = true;
  bool normalize_reward = true;
  double clip_obs = 10.0;
  double clip_reward = 10.0;
  double norm_epsilon = 1e-8;              // VecNormalize's epsilon inside sqrt(var + eps)

  void bind(ParamSet& ps);
  void validate() const;  // names the offending key
};

PpoSettings ppo_sb3_defaults();

}  // namespace rlrepro::algos
