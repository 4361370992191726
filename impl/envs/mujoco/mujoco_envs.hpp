#pragma once
// Factories of the eight Gymnasium v4 MuJoCo envs (registered by register.cpp). Each returns a
// MujocoEnv; the options are Gymnasium's constructor arguments, by name (ranges as NAME_min/_max,
// booleans as 0/1).
#include <memory>

#include "envs/env.hpp"

namespace rlrepro {

std::unique_ptr<Env> make_hopper_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_walker2d_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_half_cheetah_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_ant_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_swimmer_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_humanoid_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_inverted_pendulum_v4(const EnvOptions& opts);
std::unique_ptr<Env> make_inverted_double_pendulum_v4(const EnvOptions& opts);

}  // namespace rlrepro
