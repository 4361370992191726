// The report's pictures drawn by library calls (report_pictures.hpp): which envs get them (by the
// registry's family), the reward map's grid (71 x 71 points over [-7, 7]^2, checked against the
// env's own state_reward at a corner and the centre), the start snapshot's size, and a clear
// refusal for an env of the wrong kind.
#include "replicate/report_pictures.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "core/atomic_file.hpp"
#include "core/image.hpp"
#include "envs/multigoal/multigoal.hpp"
#include "envs/registry.hpp"
#include "tests/support/demo_reference.hpp"
#include "tests/support/temp_dir.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = rlrepro::testing::demo_paper_header("demo") + R"(
[[group]]
name = "a"
algo = "random"

[budget.short]
seeds = 1
steps = 100
eval_every = 10
eval_episodes = 1
[[budget.short.grid]]
groups = ["a"]
envs = ["Hopper-v4", "MultiGoal-v0", "Pendulum-v1", "InvertedPendulum-v4"]

[[claim]]
id = "a-learns"
says = "a learns"
where = "Fig. 1"
kind = "threshold"
metric = "final_return"
envs = ["Hopper-v4"]
group = "a"
op = ">"
bound = 0
budgets = ["short"]
)";

std::vector<std::string> lines_of(const fs::path& p) {
  std::istringstream in(rlrepro::read_file(p));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(ReportPictures, EnvsAreChosenByTheirRegistryFamily) {
  const rp::Reference ref = rp::parse_reference(kPaper, "demo.toml", "demo");
  EXPECT_EQ(rp::budget_envs_of_family(ref, "short", "mujoco"), (std::set<std::string>{"Hopper-v4", "InvertedPendulum-v4"}));
  EXPECT_EQ(rp::budget_envs_of_family(ref, "short", "multigoal"), (std::set<std::string>{"MultiGoal-v0"}));
  EXPECT_TRUE(rp::budget_envs_of_family(ref, "full", "mujoco").empty());  // no such budget
}

TEST(ReportPictures, TheRewardMapIsTheWorldsStateRewardOnA71PointGrid) {
  const fs::path dir = rlrepro::testing::fresh_temp_dir("rlrepro_report_pictures");
  std::ostringstream log;
  ASSERT_TRUE(rp::write_reward_map("MultiGoal-v0", dir / "map.csv", log)) << log.str();
  const auto rows = lines_of(dir / "map.csv");
  ASSERT_EQ(rows.size(), 1u + 71u * 71u);
  EXPECT_EQ(rows[0], "x,y,reward_distance,reward_repulsive,reward_goal,state_reward");
  auto env = rlrepro::make_env("MultiGoal-v0");
  const auto& world = dynamic_cast<const rlrepro::MultiGoalEnv&>(*env);
  // Row 1 is the corner (-7, -7); row 1 + 35 * 71 + 35 the centre (0, 0).
  for (const auto& [row, x, y] : {std::tuple{size_t{1}, -7.0, -7.0}, std::tuple{size_t{1 + 35 * 71 + 35}, 0.0, 0.0}}) {
    const auto r = world.state_reward(Eigen::Vector2d(x, y));
    const std::string cell = rows[row].substr(rows[row].rfind(',') + 1);
    EXPECT_DOUBLE_EQ(std::stod(cell), r.total()) << rows[row];
    EXPECT_DOUBLE_EQ(std::stod(rows[row].substr(0, rows[row].find(','))), x) << rows[row];
  }
  EXPECT_FALSE(rp::write_reward_map("Pendulum-v1", dir / "no.csv", log));
  EXPECT_NE(log.str().find("Pendulum-v1 is not a multi-goal world"), std::string::npos) << log.str();
  EXPECT_FALSE(fs::exists(dir / "no.csv"));
}

TEST(ReportPictures, TheSnapshotIsA256PixelFrameOfTheNominalStart) {
  const fs::path dir = rlrepro::testing::fresh_temp_dir("rlrepro_report_snapshot");
  std::ostringstream log;
  ASSERT_TRUE(rp::write_start_snapshot("Hopper-v4", dir / "figures" / "snapshot.png", log)) << log.str();
  const rlrepro::Image img = rlrepro::read_png(dir / "figures" / "snapshot.png");
  EXPECT_EQ(img.width, 256);
  EXPECT_EQ(img.height, 256);
  // Not a blank frame: the scene has more than one colour.
  bool varied = false;
  for (size_t i = 3; i < img.rgb.size() && !varied; ++i) varied = img.rgb[i] != img.rgb[i % 3];
  EXPECT_TRUE(varied);
  EXPECT_FALSE(rp::write_start_snapshot("NoSuchEnv-v0", dir / "x.png", log));
  EXPECT_NE(log.str().find("no snapshot of NoSuchEnv-v0"), std::string::npos) << log.str();
}
