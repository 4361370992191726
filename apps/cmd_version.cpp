// rlrepro version: what built this binary (commit, dirty tree, compiler, flags, library versions).
#include <iostream>

#include "command_registry.hpp"
#include "core/build_info.hpp"

namespace {
rlrepro::cli::CommandRegistrar reg("", 0, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the git commit, compiler, flags, Eigen and MuJoCo versions");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print as one JSON object");
  cmd->callback([json] {
    const auto info = rlrepro::build_info_json();
    if (*json) {
      std::cout << info.dump(2) << "\n";
      return;
    }
    std::cout << "rlrepro " << info["rlrepro_version"].get<std::string>() << "\n"
              << "git commit: " << info["git_commit"].get<std::string>()
              << (info["git_dirty"].get<bool>() ? " (dirty tree)" : " (clean tree)") << "\n"
              << "compiler: " << info["compiler"].get<std::string>() << "\n"
              << "flags: " << info["cxx_flags"].get<std::string>() << " [" << info["build_type"].get<std::string>() << "]\n"
              << "Eigen: " << info["eigen_version"].get<std::string>() << "\n"
              << "MuJoCo: " << info["mujoco_version"].get<std::string>() << "\n";
  });
});
}  // namespace
