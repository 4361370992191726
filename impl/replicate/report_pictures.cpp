#include "replicate/report_pictures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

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

namespace {

// The snapshot itself; an Error's text on failure, "" on success.
std::string draw_start_snapshot(const std::string& env_name, const std::filesystem::path& png) {
  try {
    EnvOptions nominal;
    nominal.set("reset_noise_scale", 0.0);
    auto env = make_env(env_name, nominal);
    env->reset(0);
    std::filesystem::create_directories(png.parent_path());
    write_png(png, env->render(256, 256));
    return "";
  } catch (const Error& e) {
    return e.what();
  }
}

}  // namespace

// Drawn in a forked child (the same library call, no exec): MuJoCo's error handler exits the
// process and a broken OpenGL stack can crash it, and neither may take the report down with it.
bool write_start_snapshot(const std::string& env_name, const std::filesystem::path& png, std::ostream& out) {
  int fds[2];
  if (::pipe(fds) != 0) {
    out << "[report] no snapshot of " << env_name << ": pipe failed: " << std::strerror(errno) << "\n";
    return false;
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    out << "[report] no snapshot of " << env_name << ": fork failed: " << std::strerror(errno) << "\n";
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    const std::string why = draw_start_snapshot(env_name, png);
    if (!why.empty() && ::write(fds[1], why.data(), why.size()) < 0) {
    }
    ::_exit(why.empty() ? 0 : 1);
  }
  ::close(fds[1]);
  std::string why;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    why.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && why.empty()) return true;
  if (why.empty())
    why = WIFSIGNALED(status) ? cat("the renderer died of signal ", WTERMSIG(status))
                              : cat("the renderer exited with status ", WEXITSTATUS(status), " (see stderr)");
  out << "[report] no snapshot of " << env_name << ": " << why << "\n";
  return false;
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
