// `rlrepro replicate --list-hashes`: the listing must be expand_grid's runs, line for line, with
// final.json marked exactly for the run folders that have one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "replicate/reference.hpp"
#include "replicate/run_grid.hpp"
#include "replicate/run_listing.hpp"
#include "tests/support/demo_reference.hpp"
#include "tests/support/temp_dir.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// Two blocks (the second with its own seeds and steps), a group sharing another's spec, and a group
// whose algorithm is not registered.
const std::string kFile = rlrepro::testing::demo_paper_header("listing") + rlrepro::testing::kDemoGroups + R"(
[budget.short]
seeds = 2
steps = 500
eval_every = 100
eval_episodes = 2
[[budget.short.grid]]
groups = ["a", "a-copy", "b", "ghost"]
envs = ["E1", "E2"]
[[budget.short.grid]]
groups = ["b"]
envs = ["E3"]
seeds = [10, 11]
steps = 800
)";

std::vector<std::string> lines_of(const std::string& text, bool comments) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if ((line.rfind("#", 0) == 0) == comments) out.push_back(line);
  return out;
}

}  // namespace

TEST(RunListing, EqualsTheExpandedGridAndMarksFinishedRuns) {
  const fs::path dir = rlrepro::testing::fresh_temp_dir("rlrepro_listing");
  fs::create_directories(dir / "runs");
  std::ofstream(dir / "listing.toml") << kFile;
  const rp::Reference ref = rp::load_reference(dir / "listing.toml");
  const rp::GridPlan plan = rp::expand_grid(ref, "short", dir / "runs", rlrepro::testing::demo_registry());
  // 3 groups x 2 envs x 2 seeds + b on E3 x 2 seeds; ghost is skipped.
  ASSERT_EQ(plan.runs.size(), 14u);

  // Finish two runs: the first one and b's E3 seed 11 (a folder with a final.json).
  std::set<std::string> finished;
  for (const auto& r : plan.runs)
    if (&r == &plan.runs.front() || (r.group == "b" && r.env == "E3" && r.seed == 11)) {
      fs::create_directories(r.dir);
      std::ofstream(r.dir / "final.json") << "{}";
      finished.insert(r.hash);
    }
  ASSERT_EQ(finished.size(), 2u);

  const std::string listing = rp::list_run_hashes(plan);
  const auto rows = lines_of(listing, false);
  ASSERT_EQ(rows.size(), plan.runs.size());
  int marked = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = plan.runs[i];
    const bool done = finished.count(r.hash) > 0;
    marked += done;
    const std::string expected = r.group + "\t" + r.algo + "\t" + r.env + "\t" + std::to_string(r.seed) + "\t" +
                                 std::to_string(r.spec.steps) + "\t" + r.hash + "\t" + (done ? "yes" : "no");
    EXPECT_EQ(rows[i], expected) << "line " << i;
  }
  // a-copy shares a's spec, so a's first run is finished for both groups.
  EXPECT_EQ(marked, 3);
  // The second block's own steps.
  EXPECT_NE(listing.find("b\tbeta\tE3\t10\t800\t"), std::string::npos);

  const auto comments = lines_of(listing, true);
  ASSERT_EQ(comments.size(), 2u);
  EXPECT_EQ(comments[0], "# group\talgo\tenv\tseed\tsteps\thash\tfinal_json");
  EXPECT_NE(comments[1].find("ghost"), std::string::npos);
  fs::remove_all(dir);
}
