#include "core/build_info.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "core/error.hpp"

namespace rlrepro {

std::string eigen_version() {
  return cat(EIGEN_WORLD_VERSION, ".", EIGEN_MAJOR_VERSION, ".", EIGEN_MINOR_VERSION);
}

std::string mujoco_version() {
  return cat(mj_versionString(), " (header ", mjVERSION_HEADER, ")");
}

nlohmann::json build_info_json() {
  return {
      {"rlrepro_version", build::project_version()},
      {"git_commit", build::git_commit()},
      {"git_dirty", build::git_dirty()},
      {"compiler", build::compiler()},
      {"cxx_flags", build::cxx_flags()},
      {"build_type", build::build_type()},
      {"eigen_version", eigen_version()},
      {"mujoco_version", mujoco_version()},
  };
}

}  // namespace rlrepro
