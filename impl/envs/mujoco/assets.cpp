#include "envs/mujoco/assets.hpp"

#include "core/error.hpp"

namespace rlrepro::mujoco_assets {

std::string_view xml(std::string_view file) {
  std::string known;
  for (const Asset& a : all()) {
    if (a.file == file) return a.xml;
    known += (known.empty() ? "" : ", ") + std::string(a.file);
  }
  fail("no embedded MuJoCo model '", file, "'; embedded: ", known);
}

}  // namespace rlrepro::mujoco_assets
