#pragma once
// Hyperparameters of the deterministic-policy actor-critics. TD3 is DDPG plus three changes
// (clipped double Q, target policy smoothing, delayed actor and target updates), so one settings
// struct and one update serve all three registered algorithms; the presets below only change
// defaults, and every key stays settable with --set.
//
// td3  sfujim/TD3 (Fujimoto et al.'s repository, TD3.py and main.py at commit 6a9f761): actor and
//      critics 256-256 ReLU, Adam lr 3e-4 both, batch 256, tau 0.005, gamma 0.99, twin critics,
//      target noise N(0, 0.2) clipped at 0.5 (both scaled by max_action), policy_freq 2, Gaussian
//      exploration N(0, 0.1 max_action), 25e3 uniformly random start steps, buffer 1e6 (utils.py).
// ddpg "OurDDPG", the TD3 authors' re-tuned DDPG (sfujim/TD3 OurDDPG.py and main.py at 6a9f761):
//      256-256 ReLU, Adam lr 3e-4 both, no weight decay, batch 256, tau 0.005, one critic, the same
//      Gaussian 0.1 exploration and 25e3 random start steps as TD3 (main.py shares them). (The
//      version of the TD3 paper, TD3/OurDDPG.py at 81cb580, was 400-300, Adam default lr 1e-3,
//      batch 100; the repository has since moved it to the TD3 settings above.)
// ddpg-original  Lillicrap et al. 2016, Sec. 7: 400-300 ReLU, actor lr 1e-4, critic lr 1e-3 with
//      L2 weight decay 1e-2, tau 1e-3, gamma 0.99, batch 64, buffer 1e6, actions into the critic's
//      2nd hidden layer, final layers U(-3e-3, 3e-3), Ornstein-Uhlenbeck exploration theta 0.15
//      sigma 0.2; no random start phase (updates begin once a batch is stored).
#include <cstdint>
#include <string>
#include <vector>

#include "core/param_set.hpp"

namespace rlrepro::algos {

// Exploration noise: Gaussian (TD3, OurDDPG) or Ornstein-Uhlenbeck (Lillicrap et al.).
enum class Exploration { Gaussian, Ou };

struct DeterministicSettings {
  std::vector<int> actor_hidden = {256, 256};
  std::vector<int> critic_hidden = {256, 256};
  int critic_action_layer = 0;     // 0: concat(s, a) at the input; 1: a joins after hidden layer 1
  double final_layer_init = 0.0;   // > 0: output layers ~ U(-b, b) (Lillicrap: 3e-3); 0: PyTorch default
  double actor_lr = 3e-4;
  double critic_lr = 3e-4;
  double critic_weight_decay = 0.0;  // L2 penalty folded into the critic's Adam gradient (torch semantics)
  double gamma = 0.99;
  double tau = 0.005;
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int64_t start_steps = 25000;     // uniformly random actions first
  int64_t update_after = -1;       // updates once env_step > this; -1: start_steps (main.py's t >= start)
  int updates_per_step = 1;
  bool twin_q = true;              // clipped double Q: two critics, min in the target
  int policy_delay = 2;            // actor and target updates every policy_delay-th critic update
  double target_noise = 0.2;       // std of the target policy smoothing noise (0: none, as DDPG)
  double target_noise_clip = 0.5;
  Exploration exploration = Exploration::Gaussian;
  double exploration_noise = 0.1;  // std of the Gaussian exploration noise
  double ou_theta = 0.15;
  double ou_sigma = 0.2;
  double ou_dt = 1.0;              // Euler step of the OU process (rllab's OUStrategy: 1)

  void bind(ParamSet& ps);
  void validate(const std::string& owner) const;  // names the offending key
  int64_t last_step_without_update() const { return update_after < 0 ? start_steps : update_after; }

  static DeterministicSettings td3();
  static DeterministicSettings our_ddpg();
  static DeterministicSettings original_ddpg();
};

}  // namespace rlrepro::algos
