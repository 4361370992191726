// The checked-in smoke report is rebuilt from its committed run archive (reports/runs/smoke/spac/:
// config.json, curve.csv, final.json, timing.csv of every run, and the replicate's execution.json)
// by `rlrepro analyze` and `rlrepro report` alone (and by `rlrepro reanalyze`, which runs both for
// every archived report of a budget), with no training, and the page is the same byte
// for byte except the lines that name the analysing and reporting build (which are the build that
// runs this test): the "analysed at commit" phrase, the analysis and report rows of the provenance
// table, and the sentence or warning under it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "core/atomic_file.hpp"
#include "tests/support/shell.hpp"

namespace fs = std::filesystem;

namespace {

std::string without_build_lines(const std::string& md) {
  std::istringstream in(md);
  std::ostringstream out;
  static const std::regex analysed("analysed at commit `[^`]*`( \\(uncommitted changes\\))?");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| analysis (`rlrepro analyze`) |", 0) == 0 || line.rfind("| this report (`rlrepro report`) |", 0) == 0 ||
        line.rfind("> **Warning", 0) == 0 || line.rfind("Every run", 0) == 0)
      continue;
    out << std::regex_replace(line, analysed, "analysed at commit <this build>") << "\n";
  }
  return out.str();
}

}  // namespace

TEST(RunArchive, TheSmokeReportIsRebuiltFromItsArchiveWithoutTraining) {
  const char* bin = std::getenv("RLREPRO_BINARY");
  if (!bin || !fs::exists(bin)) GTEST_SKIP() << "RLREPRO_BINARY not set (run through ctest)";
  const fs::path source = RLREPRO_TEST_SOURCE_DIR, archive = source / "reports" / "runs" / "smoke";
  ASSERT_TRUE(fs::exists(archive / "spac")) << "no archive at " << archive;
  const fs::path tmp = fs::temp_directory_path() / ("rlrepro_archive_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  const std::string dirs = " --results-dir " + (tmp / "results").string() + " --reports-dir " + (tmp / "reports").string();
  std::string out;
  // The two commands a reader types for one paper...
  ASSERT_EQ(rlrepro::testing::run_bounded(std::string(bin) + " analyze --paper spac --budget smoke --runs-dir " +
                                              archive.string() + dirs, out, 120), 0) << out;
  ASSERT_EQ(rlrepro::testing::run_bounded(std::string(bin) + " report --paper spac --budget smoke --runs-dir " +
                                              archive.string() + dirs, out, 300), 0) << out;
  const std::string two_commands = rlrepro::read_file(tmp / "reports" / "smoke" / "spac.md");
  // ...and the one command that rebuilds every archived report of a budget give the same page.
  fs::remove_all(tmp);
  ASSERT_EQ(rlrepro::testing::run_bounded(std::string(bin) + " reanalyze --budget smoke --archive " +
                                              (source / "reports" / "runs").string() + dirs, out, 300), 0) << out;
  EXPECT_NE(out.find("[reanalyze] 1 report rebuilt"), std::string::npos) << out;
  // Nothing was trained: the archive holds no checkpoint and gained no file.
  for (const auto& e : fs::recursive_directory_iterator(archive)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(e.is_directory() || name == "config.json" || name == "curve.csv" || name == "final.json" ||
                name == "timing.csv" || name == "execution.json")
        << e.path();
  }
  const std::string rebuilt = rlrepro::read_file(tmp / "reports" / "smoke" / "spac.md");
  EXPECT_EQ(rebuilt, two_commands);
  const std::string committed = rlrepro::read_file(source / "reports" / "smoke" / "spac.md");
  EXPECT_EQ(without_build_lines(rebuilt), without_build_lines(committed));
  // The figures' list is the same too (the PNG bytes depend on the matplotlib build).
  EXPECT_EQ(rlrepro::read_file(tmp / "reports" / "smoke" / "figures" / "spac" / "figures.json"),
            rlrepro::read_file(source / "reports" / "smoke" / "figures" / "spac" / "figures.json"));
  fs::remove_all(tmp);
}
