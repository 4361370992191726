#include "scipy_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rlrepro::stats::testing {

namespace {

constexpr const char* kPython = "/usr/bin/python3";
constexpr int kMissingScipy = 77;  // scipy_reference.py's exit status when SciPy cannot be imported

std::filesystem::path script_path() {
  if (const char* src = std::getenv("RLREPRO_SOURCE_DIR"); src && *src)
    return std::filesystem::path(src) / "tests" / "stats" / "scipy_reference.py";
  return std::filesystem::path(RLREPRO_STATS_TEST_DIR) / "scipy_reference.py";
}

std::string run_capturing(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    status = -1;
    return out;
  }
  char buffer[1 << 16];
  size_t got;
  while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, got);
  status = pclose(pipe);
  return out;
}

}  // namespace

std::variant<nlohmann::json, std::string> run_scipy_reference(const nlohmann::json& request) {
  if (!std::filesystem::exists(kPython)) return std::string(kPython) + " does not exist (Debian's python3 with python3-scipy is needed)";
  int status = 0;
  const auto script = script_path();
  if (!std::filesystem::exists(script)) return "reference script not found at " + script.string();

  static int call = 0;
  const auto input = std::filesystem::temp_directory_path() /
                     ("rlrepro_scipy_" + std::to_string(getpid()) + "_" + std::to_string(call++) + ".json");
  {
    std::ofstream f(input);
    f << request.dump();
  }
  const std::string out = run_capturing(std::string(kPython) + " '" + script.string() + "' < '" + input.string() + "'", status);
  std::filesystem::remove(input);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kMissingScipy)
    return std::string(kPython) + ": " + out + " (install python3-scipy)";
  // The script exists and SciPy imports, so any other failure is a real error, not a reason to skip.
  if (status != 0) throw std::runtime_error("scipy_reference.py failed (status " + std::to_string(status) + "): " + out);
  return nlohmann::json::parse(out);
}

}  // namespace rlrepro::stats::testing
