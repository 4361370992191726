// Bad input: clear errors that name the env and the step, or the offending option.
#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MujocoValidation, ActionsOfTheWrongSizeOrNotFinite) {
  auto env = test::make_mujoco("Hopper-v4");
  EXPECT_EQ(error_of([&] { env->step(Vec::Zero(3)); }), "Hopper-v4 step 1: call reset() before step()");
  env->reset(0);
  for (int t = 0; t < 11; ++t) env->step(Vec::Zero(3));
  EXPECT_EQ(error_of([&] { env->step(Vec::Zero(2)); }), "Hopper-v4 step 12: action has 2 entries, expected 3");
  Vec a = Vec::Zero(3);
  a[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { env->step(a); }), "Hopper-v4 step 12: action[1] is NaN");
  a[1] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of([&] { env->step(a); }), "Hopper-v4 step 12: action[1] is -inf");
  EXPECT_EQ(env->episode_step(), 11);  // rejected actions take no step
}

TEST(MujocoValidation, UnknownAndMalformedOptions) {
  EXPECT_NE(error_of([] { make_env("HalfCheetah-v4", EnvOptions({{"forward_weight", 1.0}})); }).find("forward_weight"),
            std::string::npos);
  EXPECT_NE(error_of([] { make_env("Ant-v4", EnvOptions({{"use_contact_forces", 2.0}})); }).find("use_contact_forces"),
            std::string::npos);
  EXPECT_NE(error_of([] { make_env("Hopper-v4", EnvOptions({{"reset_noise_scale", -1.0}})); }).find("reset_noise_scale"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              make_env("Walker2d-v4", EnvOptions({{"healthy_z_range_min", 3.0}, {"healthy_z_range_max", 2.0}}));
            }).find("healthy_z_range"),
            std::string::npos);
  const std::string unknown = error_of([] { make_env("Hoppr-v4"); });
  EXPECT_NE(unknown.find("Hopper-v4"), std::string::npos) << unknown;  // lists the known names
}

}  // namespace
}  // namespace rlrepro
