#pragma once
// Headless rendering of MuJoCo scenes: an OSMesa (software GL) context shared by the whole process,
// created on first use, and one MuJoCo render context per renderer (per env). No display needed.
#include <memory>

#include <mujoco/mujoco.h>

#include "core/image.hpp"

namespace rlrepro {

// A camera that follows one body (the robot's root), looking at it from a fixed direction.
struct TrackingCamera {
  int body = 1;             // body id to track (1 = the first body under the world)
  double distance = 3.0;    // metres from the look-at point
  double azimuth = 90.0;    // degrees; 90 looks along +y, i.e. shows the x-z plane from the side
  double elevation = -20.0; // degrees; negative looks down
  double lookat_z = -1.0;   // when >= 0, fixes the look-at height instead of following the body
};

class MujocoRenderer {
 public:
  MujocoRenderer();
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // Draws the state in `d` (as it stands: no mj_forward, so the picture shows what the env's
  // observation saw) and returns RGB rows top first. `d` is only read. Throws Error when no GL
  // context can be created. Not thread-safe across renderers (one GL context per process).
  Image render(const mjModel* m, const mjData* d, int width, int height, const TrackingCamera& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlrepro
