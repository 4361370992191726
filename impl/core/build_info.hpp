#pragma once
// What produced a result: printed by `rlrepro version` and written into every run's config.json.
#include <string>

#include <nlohmann/json.hpp>

namespace rlrepro::build {
// Defined in generated sources (cmake/BuildInfo.cmake).
const char* git_commit();
bool git_dirty();
const char* compiler();
const char* cxx_flags();
const char* build_type();
const char* project_version();
}  // namespace rlrepro::build

namespace rlrepro {

std::string eigen_version();
std::string mujoco_version();
nlohmann::json build_info_json();

}  // namespace rlrepro
