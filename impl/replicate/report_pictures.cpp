#include "replicate/report_pictures.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "envs/multigoal/multigoal.hpp"
#include "envs/registry.hpp"

namespace rlrepro::replicate {

std::set<std::string> budget_envs_of_family(const Reference& ref, const std::string& budget, const std::string& family) {
  std::set<std::string> envs;
  if (!ref.has_budget(budget)) return envs;
  for (const auto& block : ref.budget(budget).grid)
    for (const auto& env : block.envs) {
      const EnvEntry* entry = env_registry().find(env);
      if (entry && entry->family == family) envs.insert(env);
    }
  return envs;
}

bool write_start_snapshot(const std::string& env_name, const std::filesystem::path& png, std::ostream& out) {
  try {
    EnvOptions nominal;
    nominal.set("reset_noise_scale", 0.0);
    auto env = make_env(env_name, nominal);
    env->reset(0);
    std::filesystem::create_directories(png.parent_path());
    write_png(png, env->render(256, 256));
    return true;
  } catch (const Error& e) {
    out << "[report] no snapshot of " << env_name << ": " << e.what() << "\n";
    return false;
  }
}

bool write_reward_map(const std::string& env_name, const std::filesystem::path& csv, std::ostream& out) {
  try {
    auto env = make_env(env_name);
    const auto* world = dynamic_cast<const MultiGoalEnv*>(env.get());
    if (!world) fail(env_name, " is not a multi-goal world");
    write_file_atomic(csv, multigoal_reward_map_csv(*world, 71, 7.0));
    return true;
  } catch (const Error& e) {
    out << "[report] no reward map for " << env_name << ": " << e.what() << "\n";
    return false;
  }
}

}  // namespace rlrepro::replicate
