#include "replicate/run_listing.hpp"

#include <filesystem>
#include <sstream>

namespace rlrepro::replicate {

std::string list_run_hashes(const GridPlan& plan) {
  std::ostringstream out;
  out << "# group\talgo\tenv\tseed\tsteps\thash\tfinal_json\n";
  for (const PlannedRun& r : plan.runs) {
    std::error_code ec;  // an unreadable folder counts as "no final.json": the run would be (re)started
    const bool done = std::filesystem::exists(r.dir / "final.json", ec);
    out << r.group << '\t' << r.algo << '\t' << r.env << '\t' << r.seed << '\t' << r.spec.steps << '\t' << r.hash << '\t'
        << (done ? "yes" : "no") << '\n';
  }
  for (const auto& g : plan.skipped_groups) out << "# skipped: group " << g << " (its algorithm is not registered)\n";
  return out.str();
}

}  // namespace rlrepro::replicate
