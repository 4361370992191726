#pragma once
// Hyperparameters of the DQN family (DQN, Double DQN, Dueling DQN, D3QN: one implementation, two
// flags). Three named sets of defaults, each from its source:
//   nature_dqn_settings()   the DQN authors' (Mnih et al. 2015, Extended Data Table 1, and their
//                           released code, deepmind/dqn run_gpu + NeuralQLearner.lua): batch 32,
//                           replay 1M, train every 4 steps, gamma 0.99, centred RMSProp lr 2.5e-4
//                           (squared-gradient momentum 0.95, min squared gradient 0.01), epsilon
//                           1 -> 0.1 over 1M steps after a 50k-step replay start during which
//                           epsilon stays 1 and nothing is learnt, target copied every 10k agent
//                           steps, error clipped to [-1, 1] (= smooth-L1 with beta 1), evaluation
//                           at epsilon 0.05. Two readings are ours and stated: the table counts the
//                           target period in parameter updates, the code (target_q 10000 compared
//                           with numSteps) in agent steps, which we follow, as Dopamine does; and
//                           DeepMind's RMSProp adds 0.01 inside the square root, ours outside it, as
//                           torch.optim.RMSprop and MinAtar's port do (optim/rmsprop.hpp). The
//                           network defaults are MinAtar's (below): Nature's Atari CNN needs 84x84
//                           frames. van Hasselt et al. (2016) run their untuned Double DQN with
//                           these same settings. A paper's own settings (the D3QN/PPO/SAC study's
//                           Adam 6.25e-5, for one) are groups in its reference/*.toml;
//   minatar_dqn_settings()  Young & Tian (2019)'s MinAtar example DQN (kenjyoung/MinAtar
//                           examples/dqn.py): replay 1e5, batch 32,
//                           target every 1000, centred RMSprop lr 2.5e-4 (optim/rmsprop.hpp),
//                           5000 random start steps, then epsilon 1 -> 0.1 over 100k frames,
//                           train every frame, gamma 0.99, smooth-L1 loss;
//   zoo_cartpole_dqn_settings()  RL Baselines3 Zoo's tuned DQN for CartPole-v1 (DLR-RM/
//                           rl-baselines3-zoo hyperparams/dqn.yml, "Almost Tuned": lr 2.3e-3, batch 64,
//                           buffer 1e5, learning_starts 1000, gamma 0.99, target_update_interval 10,
//                           train_freq 256, gradient_steps 128, exploration_fraction 0.16 of its
//                           5e4 steps = 8000, final eps 0.04, net_arch [256, 256]) with
//                           Stable-Baselines3's DQN defaults where the Zoo is silent (Adam,
//                           smooth-L1, max_grad_norm 10, hard target copy: tau 1).
//
// budget_scale multiplies exactly these schedule lengths (rounded, at least 1 where a period):
// buffer_size, learning_starts, random_start_steps, eps_decay_start, eps_decay_steps and
// target_update_every. It changes neither the per-update quantities (batch, learning rate, gamma,
// train_every, gradient_steps) nor the network, so a short run keeps the algorithm and shrinks
// only its time scales. scaled() returns the effective settings; config.json prints the raw ones
// beside budget_scale.
#include <cstdint>
#include <string>
#include <vector>

#include "core/param_set.hpp"

namespace rlrepro::algos {

struct DqnSettings {
  bool double_q = false;             // van Hasselt et al. 2016: argmax from the online net, value from the target
  bool dueling = false;              // Wang et al. 2016: Q = V + (A - mean_a A)
  std::vector<int> hidden = {128};   // MLP hidden sizes (vector obs) or FC sizes after the conv (images)
  int conv_channels = 16;            // image obs: one conv layer (MinAtar's 16 filters)
  int conv_kernel = 3;               //            3x3, stride 1, no padding
  std::string optimizer = "rmsprop"; // rmsprop (centred, torch semantics) | adam
  double lr = 2.5e-4;
  double adam_eps = 1e-8;            // torch.optim.Adam default
  double rmsprop_alpha = 0.95;       // Nature's squared gradient momentum (MinAtar's too)
  double rmsprop_eps = 0.01;         // Nature's min squared gradient (here outside the sqrt)
  double rmsprop_momentum = 0.0;     // MinAtar's later dqn.py uses 0.95; the earlier one none
  bool rmsprop_centered = true;
  double max_grad_norm = 0.0;        // global-norm clipping; 0 = off
  double gamma = 0.99;
  double smooth_l1_beta = 1.0;       // smooth-L1 threshold (torch default 1 = Huber with delta 1)
  int batch_size = 32;
  int64_t buffer_size = 1000000;
  int64_t learning_starts = 50000;   // first update once this many transitions are stored
  int64_t random_start_steps = 0;    // uniformly random actions for the first N env steps
  int train_every = 4;               // env steps between training rounds (k)
  int gradient_steps = 1;            // minibatch updates per training round
  int64_t target_update_every = 10000;  // env steps between hard target copies (C)
  double eps_start = 1.0;
  double eps_end = 0.1;
  int64_t eps_decay_start = 50000;   // env step at which the linear decay begins (Nature: learn_start)
  int64_t eps_decay_steps = 1000000; // length of the linear decay
  double eval_epsilon = 0.05;        // Nature's evaluation epsilon
  int heldout_states = 500;          // first N observed states, for the mean max-Q diagnostic
  double budget_scale = 1.0;

  void bind(ParamSet& ps);
  void validate() const;        // names the offending key
  DqnSettings scaled() const;   // the effective settings: schedule lengths times budget_scale
};

DqnSettings nature_dqn_settings();
DqnSettings minatar_dqn_settings();
DqnSettings zoo_cartpole_dqn_settings();

}  // namespace rlrepro::algos
