#pragma once
// The D3QN paper's Atari preprocessing as one composition of the wrappers, in OpenAI Baselines'
// order (innermost first): sticky actions (off by default: the MinAtar games have them built in)
// -> random no-op starts -> end of episode on life loss (only when the env reports "lives") ->
// reward clipping -> frame stacking. Frame skipping and 84x84 grey-scale resizing are left out:
// the MinAtar-style games are already one decision per tick and 10x10.
#include <memory>

#include "envs/env.hpp"

namespace rlrepro {

struct AtariPreprocessingOptions {
  double sticky_action_prob = 0.0;  // 0: no StickyActions wrapper
  int noop_max = 30;                // 0: no NoopReset wrapper
  bool episodic_life = true;        // applied only when the env reports "lives"
  bool clip_rewards = true;
  int frame_stack = 4;              // <= 1: no FrameStack wrapper
};

std::unique_ptr<Env> wrap_atari_preprocessing(std::unique_ptr<Env> env, const AtariPreprocessingOptions& opts = {});

}  // namespace rlrepro
