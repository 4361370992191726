#pragma once
// Linear epsilon decay of DQN exploration: eps_start until decay_start, then a straight line to
// eps_end over decay_steps env steps, then eps_end. With decay_start 0 this is Stable-Baselines3's
// linear_schedule over exploration_fraction x total steps; with decay_start = replay start it is
// MinAtar's dqn.py (which decays over t - REPLAY_START_SIZE).
#include <algorithm>
#include <cstdint>

namespace rlrepro::algos {

struct EpsilonSchedule {
  double start = 1.0, end = 0.1;
  int64_t decay_start = 0, decay_steps = 1000000;

  // env_step: transitions observed so far (the epsilon of the action about to be taken).
  double operator()(int64_t env_step) const {
    if (env_step <= decay_start) return start;
    if (decay_steps <= 0) return end;
    const double progress =
        std::min(1.0, static_cast<double>(env_step - decay_start) / static_cast<double>(decay_steps));
    return start + progress * (end - start);
  }
};

}  // namespace rlrepro::algos
