#include "command_registry.hpp"

namespace rlrepro::cli {

std::vector<Registration>& registrations() {
  static std::vector<Registration> all;
  return all;
}

CommandRegistrar::CommandRegistrar(std::string parent, int order, Setup setup) {
  registrations().push_back({std::move(parent), order, std::move(setup)});
}

}  // namespace rlrepro::cli
