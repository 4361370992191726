// Headless rendering through OSMesa: the frame is not blank, the tracked robot (drawn in rgba
// 0.8 0.6 0.4, so its shaded pixels have red well above blue) is visible near the image centre,
// the background (blue-grey floor, black sky) has no such pixels, and rendering leaves the
// simulation untouched.
#include <gtest/gtest.h>

#include <algorithm>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

bool robot_coloured(const uint8_t* p) { return int(p[0]) - int(p[2]) > 30; }

TEST(MujocoRender, RobotIsVisibleAgainstTheBackground) {
  for (const char* name : test::kAllMujocoEnvs) {
    SCOPED_TRACE(name);
    auto env = test::make_mujoco(name, test::no_noise());
    env->reset(0);
    const int w = 160, h = 120;
    const Image im = env->render(w, h);
    ASSERT_EQ(im.width, w);
    ASSERT_EQ(im.height, h);
    ASSERT_EQ(im.rgb.size(), size_t(w * h * 3));
    int robot = 0, border = 0;
    double cx = 0, cy = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!robot_coloured(im.pixel(x, y))) continue;
        ++robot;
        cx += x;
        cy += y;
        if (x < w / 10 || x >= w - w / 10 || y < h / 10 || y >= h - h / 10) ++border;
      }
    // The robot covers a visible share of the frame, centred (the camera tracks the root body),
    // and the frame's outer band is background.
    EXPECT_GT(robot, w * h / 200) << robot;
    ASSERT_GT(robot, 0);
    EXPECT_NEAR(cx / robot, w / 2.0, w / 4.0);
    EXPECT_NEAR(cy / robot, h / 2.0, h / 3.0);
    EXPECT_LT(border, robot / 10 + 1);
    int lo = 255, hi = 0;
    for (uint8_t v : im.rgb) {
      lo = std::min<int>(lo, v);
      hi = std::max<int>(hi, v);
    }
    EXPECT_GT(hi - lo, 100);  // not blank
  }
}

TEST(MujocoRender, RenderingDoesNotChangeTheEpisode) {
  auto a = test::make_mujoco("Hopper-v4");
  auto b = test::make_mujoco("Hopper-v4");
  a->reset(3);
  b->reset(3);
  Rng rng(3);
  for (int t = 0; t < 10; ++t) {
    const Vec act = test::uniform_action(*a, rng);
    if (t % 3 == 0) a->render(64, 48);
    const Vec oa = a->step(act).obs;
    ASSERT_EQ(oa, b->step(act).obs) << t;
  }
  EXPECT_EQ(a->render(200, 150).width, 200);  // a larger frame after a smaller one
}

}  // namespace
}  // namespace rlrepro
