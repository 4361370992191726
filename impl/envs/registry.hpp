#pragma once
// Environments by name. Each family registers its envs in its own register_*_envs() function
// (called once from registry.cpp), so `make_env` lists every known name when given a wrong one.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "envs/env.hpp"

namespace rlrepro {

using EnvFactory = std::function<std::unique_ptr<Env>(const EnvOptions&)>;

struct EnvEntry {
  std::string name;
  std::string family;       // "classic", "multigoal", "minatar", "mujoco"
  std::string description;  // one line
  EnvFactory make;
};

class EnvRegistry {
 public:
  void add(EnvEntry entry);
  const std::vector<EnvEntry>& entries() const { return entries_; }
  const EnvEntry* find(const std::string& name) const;

 private:
  std::vector<EnvEntry> entries_;
};

const EnvRegistry& env_registry();
std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& opts = {});
std::vector<std::string> env_names();

// Defined by each family (impl/envs/<family>/register.cpp).
void register_classic_envs(EnvRegistry& reg);
void register_mujoco_envs(EnvRegistry& reg);

}  // namespace rlrepro
