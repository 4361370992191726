#pragma once
// The MJCF models compiled into the binary (impl/envs/mujoco/assets/*.xml, embedded at build time).
#include <string>
#include <string_view>
#include <vector>

namespace rlrepro::mujoco_assets {

struct Asset {
  std::string_view file;  // e.g. "hopper.xml"
  std::string_view xml;   // the file's bytes, exactly
};

const std::vector<Asset>& all();
// The text of one asset; throws Error listing the known files when `file` is not embedded.
std::string_view xml(std::string_view file);

}  // namespace rlrepro::mujoco_assets
