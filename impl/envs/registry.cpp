#include "envs/registry.hpp"

#include "core/error.hpp"

namespace rlrepro {

void EnvRegistry::add(EnvEntry entry) {
  if (find(entry.name)) fail("environment '", entry.name, "' registered twice");
  entries_.push_back(std::move(entry));
}

const EnvEntry* EnvRegistry::find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

const EnvRegistry& env_registry() {
  static const EnvRegistry reg = [] {
    EnvRegistry r;
    register_classic_envs(r);
    register_mujoco_envs(r);
    return r;
  }();
  return reg;
}

std::vector<std::string> env_names() {
  std::vector<std::string> names;
  for (const auto& e : env_registry().entries()) names.push_back(e.name);
  return names;
}

std::unique_ptr<Env> make_env(const std::string& name, const EnvOptions& opts) {
  const EnvEntry* e = env_registry().find(name);
  if (!e) {
    const auto names = env_names();
    fail("unknown environment '", name, "'; known: ", names.empty() ? std::string("(none)") : join(names));
  }
  return e->make(opts);
}

}  // namespace rlrepro
