#pragma once
// The groups and the registry that the grid tests share: two registered algorithms, a group whose
// spec equals another's (so they share run folders), and a group whose algorithm is not registered
// (so the grid must skip it and say so). Each test adds its own [paper] and [budget] tables.
#include <string>

#include "replicate/run_grid.hpp"

namespace rlrepro::testing {

inline const char* kDemoGroups = R"(
[[group]]
name = "a"
algo = "alpha"
set = { lr = 0.001 }
source = { lr = "paper" }

[[group]]
name = "a-copy"
algo = "alpha"
set = { lr = 0.001 }
source = { lr = "same as a" }

[[group]]
name = "b"
algo = "beta"

[[group]]
name = "ghost"
algo = "not-written-yet"
)";

inline std::string demo_paper_header(const std::string& id) {
  return "[paper]\nid = \"" + id + "\"\ntitle = \"" + id + "\"\nseed_file = \"" + id + ".txt\"\n";
}

// "alpha" and "beta" are registered; a run's resolved parameters are its overrides plus one default,
// so a change of override changes the hash and a default shows up in the resolved spec.
inline replicate::RegistryView demo_registry() {
  replicate::RegistryView v;
  v.has_algo = [](const std::string& a) { return a == "alpha" || a == "beta"; };
  v.resolve = [](const TrainSpec& s) {
    return nlohmann::json{{"overrides", s.overrides}, {"default_gamma", 0.99}};
  };
  return v;
}

}  // namespace rlrepro::testing
