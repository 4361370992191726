#pragma once
// Subcommands register themselves from their own files: `static CommandRegistrar r("env", setup);`
// adds setup(app) under the `env` subcommand ("" = top level). main() builds the tree in order of
// depth, so `env` exists before `env rollout` attaches to it.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rlrepro::cli {

using Setup = std::function<void(CLI::App& parent)>;

struct Registration {
  std::string parent;  // space-separated path of the parent command, "" for the top level
  int order;           // smaller first among siblings (controls --help order)
  Setup setup;
};

std::vector<Registration>& registrations();

struct CommandRegistrar {
  CommandRegistrar(std::string parent, int order, Setup setup);
};

}  // namespace rlrepro::cli
