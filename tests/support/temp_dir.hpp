#pragma once
// A fresh, empty scratch folder per test process: <tmp>/<name>_<pid>, emptied if a previous run
// of the same process id left it behind.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace rlrepro::testing {

inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace rlrepro::testing
