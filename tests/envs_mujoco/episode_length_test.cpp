// Sanity of the dynamics as a whole: episode lengths under uniform random actions from qpos0
// (reset_noise_scale 0) fall in generous bands around ENV-SPECS.md's measured ranges
// (MuJoCo 2.2.2, 20 seeds), and the simulator never runs out of contact or constraint slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

struct Band {
  const char* env;
  int spec_lo, spec_hi;  // ENV-SPECS table
  int seeds;
};

std::vector<int> episode_lengths(const std::string& name, int seeds) {
  std::vector<int> lengths;
  for (int s = 0; s < seeds; ++s) {
    auto env = test::make_mujoco(name, test::no_noise());
    env->reset(s);
    Rng rng(1000 + s);
    int t = 0;
    for (;;) {
      const auto r = env->step(test::uniform_action(*env, rng));
      ++t;
      if (r.terminated || r.truncated) break;
    }
    EXPECT_EQ(env->data()->warning[mjWARN_CONTACTFULL].number, 0) << name;
    EXPECT_EQ(env->data()->warning[mjWARN_CNSTRFULL].number, 0) << name;
    EXPECT_EQ(env->data()->warning[mjWARN_BADQACC].number, 0) << name;
    lengths.push_back(t);
  }
  std::sort(lengths.begin(), lengths.end());
  return lengths;
}

TEST(MujocoEpisodes, LengthsUnderRandomActionsAreAsMeasuredOnGymnasium) {
  // Bands: the spec's range widened by a factor 2 each way (our seeds and generator differ from
  // the 20 seeds behind the table), checked on the median and on the extremes.
  for (const Band b : {Band{"InvertedPendulum-v4", 3, 16, 20}, Band{"InvertedDoublePendulum-v4", 4, 12, 20},
                       Band{"Hopper-v4", 9, 47, 20}, Band{"Walker2d-v4", 11, 35, 20},
                       Band{"Humanoid-v4", 17, 36, 10}}) {
    SCOPED_TRACE(b.env);
    const auto len = episode_lengths(b.env, b.seeds);
    const int median = len[len.size() / 2];
    EXPECT_GE(median, b.spec_lo);
    EXPECT_LE(median, b.spec_hi);
    EXPECT_GE(len.front(), b.spec_lo / 2);
    EXPECT_LE(len.back(), b.spec_hi * 2);
  }
}

TEST(MujocoEpisodes, AntEndsMostlyEarlyCheetahAndSwimmerRunToTheLimit) {
  const auto ant = episode_lengths("Ant-v4", 9);
  EXPECT_GE(ant[4], 14 / 2);  // spec median about 75 in 14..1000
  EXPECT_LE(ant[4], 75 * 4);
  for (const char* name : {"HalfCheetah-v4", "Swimmer-v4"}) {
    const auto len = episode_lengths(name, 2);
    EXPECT_EQ(len.front(), 1000) << name;
  }
}

}  // namespace
}  // namespace rlrepro
