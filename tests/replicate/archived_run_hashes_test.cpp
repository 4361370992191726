// Every trained run in the committed archives (reports/runs/<budget>/<paper>/<hash>/) is found again
// by today's code: its spec, resolved with today's defaults, hashes to its folder's name. A default
// changed in code, or a parameter added without ParamSet::add_later, fails here and names the run,
// instead of making the next replication start the paper over in silence.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "replicate/engine.hpp"
#include "replicate/spec_hash.hpp"
#include "train/trainer.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;

TEST(ArchivedRuns, TodaysCodeGivesEveryArchivedRunItsFolderName) {
  const fs::path archive = rp::locate_source_dir() / "reports" / "runs";
  ASSERT_TRUE(fs::is_directory(archive)) << archive;
  size_t checked = 0;
  for (const auto& budget : fs::directory_iterator(archive)) {
    if (!budget.is_directory()) continue;
    for (const auto& paper : fs::directory_iterator(budget.path())) {
      if (!paper.is_directory()) continue;
      for (const auto& run : fs::directory_iterator(paper.path())) {
        const fs::path config_file = run.path() / "config.json";
        if (!fs::exists(config_file)) continue;
        const auto config = nlohmann::json::parse(rlrepro::read_file(config_file));
        if (config.contains("imported")) continue;  // published curves: named by their file's content
        const rlrepro::TrainSpec spec = rlrepro::TrainSpec::from_json(config.at("spec"));
        EXPECT_EQ(rp::spec_hash(spec, rlrepro::resolved_algo_params(spec)), run.path().filename().string())
            << run.path() << " (" << spec.algo << " on " << spec.env << ")";
        ++checked;
      }
    }
  }
  // The smoke archive and the five short ones hold a few hundred trained runs.
  EXPECT_GT(checked, 300u);
}
