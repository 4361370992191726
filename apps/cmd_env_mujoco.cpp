// rlrepro env xml NAME: the MJCF text a MuJoCo env loads, byte for byte (it is compiled into the
// binary, so this is also the way to get the model out for other tools).
#include <iostream>
#include <memory>
#include <string>

#include "command_registry.hpp"
#include "core/error.hpp"
#include "envs/registry.hpp"

namespace {
rlrepro::cli::CommandRegistrar reg("env", 10, [](CLI::App& env) {
  auto* cmd = env.add_subcommand("xml", "Print the MJCF model of a MuJoCo env exactly as the env loads it");
  auto name = std::make_shared<std::string>();
  cmd->add_option("name", *name, "Environment name, e.g. Hopper-v4")->required();
  cmd->callback([name] {
    const auto e = rlrepro::make_env(*name);
    const std::string xml = e->model_xml();
    if (xml.empty()) rlrepro::fail("env xml: ", *name, " is not a MuJoCo env (it has no MJCF model)");
    std::cout << xml << std::flush;
  });
});
}  // namespace
