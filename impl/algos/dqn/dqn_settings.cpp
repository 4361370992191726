#include "algos/dqn/dqn_settings.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "optim/rmsprop.hpp"

namespace rlrepro::algos {

void DqnSettings::bind(ParamSet& ps) {
  ps.add("double_q", &double_q, "Double DQN target (van Hasselt et al. 2016): argmax from the online net, value from the target");
  ps.add("dueling", &dueling, "dueling head (Wang et al. 2016, mean-subtracted advantage)");
  ps.add("hidden", &hidden,
         "hidden sizes: MLP for vector obs, FC after the conv for image obs (MinAtar: 128; Zoo CartPole: 256,256)");
  ps.add("conv_channels", &conv_channels, "image obs: filters of the one 3x3 stride-1 conv (MinAtar: 16)");
  ps.add("conv_kernel", &conv_kernel, "image obs: conv kernel size (MinAtar: 3)");
  ps.add("optimizer", &optimizer, "rmsprop (centred, torch semantics; Nature DQN, MinAtar dqn.py) or adam (SB3)");
  ps.add("lr", &lr, "learning rate (Nature DQN, MinAtar: 2.5e-4; Zoo CartPole: 2.3e-3)");
  ps.add("adam_eps", &adam_eps, "Adam epsilon (torch default 1e-8)");
  ps.add("rmsprop_alpha", &rmsprop_alpha, "RMSprop squared-gradient momentum (Nature DQN, MinAtar: 0.95)");
  ps.add("rmsprop_eps", &rmsprop_eps, "RMSprop eps, outside the sqrt as in torch (Nature DQN min squared gradient, inside its sqrt; MinAtar: 0.01)");
  ps.add("rmsprop_momentum", &rmsprop_momentum, "RMSprop gradient momentum (MinAtar dqn.py 3f078e51: 0.95)");
  ps.add("rmsprop_centered", &rmsprop_centered, "centred RMSprop (Nature DQN, MinAtar: true)");
  ps.add("max_grad_norm", &max_grad_norm, "global gradient-norm clip, 0 = off (Nature DQN, MinAtar: off; SB3: 10)");
  ps.add("gamma", &gamma, "discount (Nature DQN, MinAtar, Zoo: 0.99)");
  ps.add("smooth_l1_beta", &smooth_l1_beta, "smooth-L1 loss threshold beta (Nature DQN's error clipping to [-1, 1], MinAtar, SB3: 1)");
  ps.add("batch_size", &batch_size, "minibatch size (Nature DQN, MinAtar: 32; Zoo CartPole: 64)");
  ps.add("buffer_size", &buffer_size, "replay capacity (Nature DQN: 1000000; MinAtar, Zoo: 100000); scaled by budget_scale");
  ps.add("learning_starts", &learning_starts,
         "first update once this many transitions are stored (Nature DQN: 50000; MinAtar: 5000; Zoo: 1000); scaled");
  ps.add("random_start_steps", &random_start_steps,
         "uniformly random actions for the first N env steps (Nature DQN: 0, its epsilon is 1 until learning starts; MinAtar: 5000; Zoo/SB3: 1000); scaled");
  ps.add("train_every", &train_every, "env steps between training rounds (Nature DQN: 4; MinAtar: 1; Zoo: 256)");
  ps.add("gradient_steps", &gradient_steps, "minibatch updates per training round (Nature DQN, MinAtar: 1; Zoo: 128)");
  ps.add("target_update_every", &target_update_every,
         "env steps between hard target copies (Nature DQN code: 10000 agent steps; MinAtar: 1000; Zoo: 10); scaled");
  ps.add("eps_start", &eps_start, "initial exploration epsilon (all sources: 1.0)");
  ps.add("eps_end", &eps_end, "final exploration epsilon (Nature DQN, MinAtar: 0.1; Zoo CartPole: 0.04)");
  ps.add("eps_decay_start", &eps_decay_start, "env step where the linear decay begins (Nature DQN: 50000, its learn_start; MinAtar: 5000; Zoo: 0); scaled");
  ps.add("eps_decay_steps", &eps_decay_steps,
         "env steps of the linear decay (Nature DQN: 1e6; MinAtar: 1e5; Zoo: 0.16 x 5e4 = 8000); scaled");
  ps.add("eval_epsilon", &eval_epsilon, "epsilon of evaluation episodes (Nature DQN: 0.05; SB3's deterministic evaluation: 0)");
  ps.add("heldout_states", &heldout_states,
         "the first N observed states, kept for the mean max-Q diagnostic at each evaluation (Nature DQN Fig. 2, held-out states)");
  ps.add("budget_scale", &budget_scale,
         "multiplies buffer_size, learning_starts, random_start_steps, eps_decay_start, eps_decay_steps, "
         "target_update_every (for short runs); 1 = the source's schedule");
}

void DqnSettings::validate() const {
  const auto bad = [](const char* key, const auto& value, const char* need) {
    fail("dqn: parameter '", key, "' = ", value, " is invalid; need ", need);
  };
  const auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (hidden.empty()) bad("hidden", "[]", "at least one hidden layer");
  for (int h : hidden)
    if (h <= 0) bad("hidden", h, "positive layer sizes");
  if (conv_channels <= 0) bad("conv_channels", conv_channels, "> 0");
  if (conv_kernel <= 0) bad("conv_kernel", conv_kernel, "> 0");
  if (optimizer != "adam" && optimizer != "rmsprop") bad("optimizer", optimizer, "adam or rmsprop");
  if (!finite_nonneg(lr)) bad("lr", lr, ">= 0");
  if (!(adam_eps > 0) || !std::isfinite(adam_eps)) bad("adam_eps", adam_eps, "> 0");
  if (!(rmsprop_alpha >= 0 && rmsprop_alpha < 1)) bad("rmsprop_alpha", rmsprop_alpha, "a value in [0, 1)");
  if (!finite_nonneg(rmsprop_eps)) bad("rmsprop_eps", rmsprop_eps, ">= 0");
  if (!(rmsprop_momentum >= 0 && rmsprop_momentum < 1)) bad("rmsprop_momentum", rmsprop_momentum, "a value in [0, 1)");
  if (!finite_nonneg(max_grad_norm)) bad("max_grad_norm", max_grad_norm, ">= 0 (0 = off)");
  if (!(gamma >= 0 && gamma <= 1)) bad("gamma", gamma, "a value in [0, 1]");
  if (!(smooth_l1_beta > 0) || !std::isfinite(smooth_l1_beta)) bad("smooth_l1_beta", smooth_l1_beta, "> 0");
  if (batch_size <= 0) bad("batch_size", batch_size, "> 0");
  if (buffer_size <= 0) bad("buffer_size", buffer_size, "> 0");
  if (learning_starts < 0) bad("learning_starts", learning_starts, ">= 0");
  if (random_start_steps < 0) bad("random_start_steps", random_start_steps, ">= 0");
  if (train_every <= 0) bad("train_every", train_every, "> 0");
  if (gradient_steps < 0) bad("gradient_steps", gradient_steps, ">= 0");
  if (target_update_every <= 0) bad("target_update_every", target_update_every, "> 0");
  if (!(eps_start >= 0 && eps_start <= 1)) bad("eps_start", eps_start, "a value in [0, 1]");
  if (!(eps_end >= 0 && eps_end <= 1)) bad("eps_end", eps_end, "a value in [0, 1]");
  if (eps_decay_start < 0) bad("eps_decay_start", eps_decay_start, ">= 0");
  if (eps_decay_steps < 0) bad("eps_decay_steps", eps_decay_steps, ">= 0");
  if (!(eval_epsilon >= 0 && eval_epsilon <= 1)) bad("eval_epsilon", eval_epsilon, "a value in [0, 1]");
  if (heldout_states < 0) bad("heldout_states", heldout_states, ">= 0 (0 = no held-out diagnostic)");
  if (!(budget_scale > 0) || !std::isfinite(budget_scale)) bad("budget_scale", budget_scale, "> 0");
}

DqnSettings DqnSettings::scaled() const {
  DqnSettings s = *this;
  const auto scale = [&](int64_t v, int64_t at_least) {
    return std::max<int64_t>(at_least, static_cast<int64_t>(std::llround(static_cast<double>(v) * budget_scale)));
  };
  s.buffer_size = scale(buffer_size, 1);
  s.learning_starts = scale(learning_starts, 0);
  s.random_start_steps = scale(random_start_steps, 0);
  s.eps_decay_start = scale(eps_decay_start, 0);
  s.eps_decay_steps = scale(eps_decay_steps, 0);
  s.target_update_every = scale(target_update_every, 1);
  s.budget_scale = 1.0;
  return s;
}

DqnSettings nature_dqn_settings() { return DqnSettings{}; }

DqnSettings minatar_dqn_settings() {
  DqnSettings s;
  const optim::RmspropConfig rms = optim::minatar_dqn_rmsprop(true);
  s.hidden = {128};
  s.optimizer = "rmsprop";
  s.lr = rms.lr;
  s.rmsprop_alpha = rms.alpha;
  s.rmsprop_eps = rms.eps;
  s.rmsprop_momentum = rms.momentum;
  s.rmsprop_centered = rms.centered;
  s.batch_size = 32;
  s.buffer_size = 100000;
  s.learning_starts = 5000;     // REPLAY_START_SIZE: no update before it
  s.random_start_steps = 5000;  // and uniformly random actions until then
  s.train_every = 1;            // TRAINING_FREQ
  s.gradient_steps = 1;
  s.target_update_every = 1000;  // TARGET_NETWORK_UPDATE_FREQ (counted in updates there = env steps here)
  s.eps_start = 1.0;
  s.eps_end = 0.1;
  s.eps_decay_start = 5000;      // epsilon decays over t - REPLAY_START_SIZE
  s.eps_decay_steps = 100000;    // FIRST_N_FRAMES
  s.eval_epsilon = 0.0;          // dqn.py has no evaluation episodes; ours are greedy
  return s;
}

DqnSettings zoo_cartpole_dqn_settings() {
  DqnSettings s;
  s.hidden = {256, 256};
  s.optimizer = "adam";
  s.lr = 2.3e-3;
  s.max_grad_norm = 10.0;  // SB3 DQN default
  s.batch_size = 64;
  s.buffer_size = 100000;
  s.learning_starts = 1000;
  s.random_start_steps = 1000;  // SB3 samples the action space until learning_starts
  s.train_every = 256;
  s.gradient_steps = 128;
  s.target_update_every = 10;
  s.eps_start = 1.0;
  s.eps_end = 0.04;
  s.eps_decay_start = 0;
  s.eps_decay_steps = 8000;  // exploration_fraction 0.16 x n_timesteps 5e4
  s.eval_epsilon = 0.0;      // the Zoo evaluates deterministically: greedy
  return s;
}

}  // namespace rlrepro::algos
