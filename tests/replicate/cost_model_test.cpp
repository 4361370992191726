// The run-time estimates behind `--dry-run` and the ETA: which earlier runs count as a
// measurement, and how several are combined. Expected rates are the hand-computed
// env_steps / wall_s of the fixtures written here.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "execute/cost_model.hpp"
#include "tests/support/temp_dir.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

rlrepro::TrainSpec spec(uint64_t seed) {
  rlrepro::TrainSpec s;
  s.algo = "ddpg";
  s.env = "HalfCheetah-v4";
  s.seed = seed;
  s.steps = 50000;
  return s;
}

// A run folder as the trainer leaves it: config.json always, final.json only when it finished.
void write_run(const fs::path& dir, const rlrepro::TrainSpec& s, const char* status, double steps, double wall) {
  fs::create_directories(dir);
  rlrepro::write_file_atomic(dir / "config.json", json{{"spec", s.to_json()}}.dump());
  // A warm-up-only timing row (simulator speed) that must not be mistaken for the run's rate.
  rlrepro::write_file_atomic(dir / "timing.csv", "env_step,wall_s,env_steps_per_s\n10000,1,10000\n");
  if (status)
    rlrepro::write_file_atomic(dir / "final.json",
                               json{{"status", status}, {"env_steps", steps}, {"wall_s", wall}}.dump());
}

}  // namespace

TEST(CostModel, WithoutFinishedRunsUsesTheTable) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_cost_none");
  write_run(root / "interrupted", spec(0), nullptr, 0, 0);
  write_run(root / "failed", spec(1), "failed", 20000, 10);
  const rp::CostModel m = rp::CostModel::from_runs(root);
  EXPECT_FALSE(m.measured(spec(5)));
  EXPECT_DOUBLE_EQ(m.steps_per_second(spec(5)), rp::table_steps_per_second("ddpg"));
  EXPECT_DOUBLE_EQ(m.estimate_seconds(spec(5)), 50000.0 / rp::table_steps_per_second("ddpg"));
  fs::remove_all(root);
}

TEST(CostModel, FinishedRunsGiveTheMedianRate) {
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_cost_median");
  write_run(root / "a", spec(0), "complete", 50000, 250);   // 200 steps/s
  write_run(root / "b", spec(1), "complete", 50000, 200);   // 250 steps/s
  write_run(root / "c", spec(2), "complete", 50000, 2000);  // 25 steps/s: machine suspended mid-run
  write_run(root / "d", spec(3), nullptr, 0, 0);            // interrupted: ignored
  rp::CostModel m = rp::CostModel::from_runs(root);
  ASSERT_TRUE(m.measured(spec(9)));
  EXPECT_DOUBLE_EQ(m.steps_per_second(spec(9)), 200.0);
  EXPECT_DOUBLE_EQ(m.estimate_seconds(spec(9)), 250.0);
  m.add_measurement(spec(4), 300.0);  // even count: mean of the middle two (200, 250)
  EXPECT_DOUBLE_EQ(m.steps_per_second(spec(9)), 225.0);
  fs::remove_all(root);
}

TEST(CostModel, RatesAreKeptApartBySettings) {
  rp::CostModel m;
  rlrepro::TrainSpec wide = spec(0);
  wide.overrides = {"hidden=400,300"};
  m.add_measurement(spec(0), 200.0);
  m.add_measurement(wide, 100.0);
  EXPECT_DOUBLE_EQ(m.steps_per_second(spec(1)), 200.0);
  EXPECT_DOUBLE_EQ(m.steps_per_second(wide), 100.0);
  rlrepro::TrainSpec other_env = spec(0);
  other_env.env = "Hopper-v4";
  EXPECT_FALSE(m.measured(other_env));
}

// The dry run's "on Eigen's product" total: each run's estimate (measured or from the table) times
// its algorithm's GEMM speed-up, the table's other column.
TEST(CostModel, TheEigenEstimateIsTheEstimateTimesTheTablesSpeedup) {
  const rp::TableRate ddpg = rp::table_rate("ddpg");
  EXPECT_GT(ddpg.gemm_speedup, 1.0);
  EXPECT_DOUBLE_EQ(rp::table_steps_per_second("ddpg"), ddpg.eigen_steps_per_second * ddpg.gemm_speedup);
  const fs::path root = rlrepro::testing::fresh_temp_dir("rlrepro_cost_eigen");
  rp::CostModel table_only = rp::CostModel::from_runs(root);
  const double on_eigen = 50000.0 / ddpg.eigen_steps_per_second;  // (steps / (e s)) s, to rounding
  EXPECT_NEAR(table_only.eigen_estimate_seconds(spec(0)), on_eigen, 1e-12 * on_eigen);
  write_run(root / "a", spec(0), "complete", 50000, 250);  // 200 steps/s measured here
  const rp::CostModel measured = rp::CostModel::from_runs(root);
  EXPECT_DOUBLE_EQ(measured.eigen_estimate_seconds(spec(1)), 250.0 * ddpg.gemm_speedup);
  fs::remove_all(root);
}
