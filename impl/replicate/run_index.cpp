#include "replicate/run_index.hpp"

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;
using json = nlohmann::json;

RunIndex RunIndex::scan(const GridPlan& plan) {
  RunIndex index;
  index.missing_algos = plan.missing_algos;
  index.skipped_groups = plan.skipped_groups;
  for (const auto& p : plan.runs) {
    RunRecord r;
    r.group = p.group;
    r.algo = p.algo;
    r.env = p.env;
    r.hash = p.hash;
    r.seed = p.seed;
    r.dir = p.dir;
    r.planned_steps = p.spec.steps;
    r.status = "missing";
    try {
      if (fs::exists(p.dir / "config.json")) {
        const json config = json::parse(read_file(p.dir / "config.json"));
        r.git_commit = config.value("/build/git_commit"_json_pointer, std::string());
      }
      if (fs::exists(p.dir / "final.json")) {
        const json f = json::parse(read_file(p.dir / "final.json"));
        r.status = f.value("status", "failed");
        r.message = f.value("message", "");
        r.wall_s = f.value("wall_s", 0.0);
        r.env_steps = f.value("env_steps", int64_t{0});
      } else if (fs::exists(p.dir / kCrashFile)) {
        const json c = json::parse(read_file(p.dir / kCrashFile));
        r.status = "crashed";
        r.message = c.value("message", "");
      }
    } catch (const json::exception& e) {
      r.status = "failed";
      r.message = cat("unreadable run files in ", p.dir.string(), ": ", e.what());
    }
    index.runs.push_back(std::move(r));
  }
  return index;
}

std::vector<const RunRecord*> RunIndex::select(const std::string& group, const std::string& env) const {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs)
    if (r.group == group && r.env == env) out.push_back(&r);
  return out;
}

json RunIndex::to_json() const {
  json runs_json = json::array();
  for (const auto& r : runs)
    runs_json.push_back({{"group", r.group},
                         {"algo", r.algo},
                         {"env", r.env},
                         {"seed", r.seed},
                         {"hash", r.hash},
                         {"dir", r.dir.string()},
                         {"status", r.status},
                         {"message", r.message},
                         {"wall_s", r.wall_s},
                         {"env_steps", r.env_steps},
                         {"planned_steps", r.planned_steps},
                         {"git_commit", r.git_commit}});
  return {{"runs", runs_json}, {"missing_algos", missing_algos}, {"skipped_groups", skipped_groups}};
}

}  // namespace rlrepro::replicate
