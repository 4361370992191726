// The archive walk of `rlrepro reanalyze` refuses what it cannot rebuild, before analysing anything:
// an archive folder that names no paper (with the papers listed) and an archive with nothing in it
// (for the budget asked). The rebuild itself is tested end to end on the smoke archive
// (e2e/archive_reanalysis_test.cpp).
#include "replicate/reanalysis.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;

namespace {

std::string error_of(const rp::EnginePaths& paths, const rp::ReanalysisOptions& o) {
  std::ostringstream out;
  try {
    rp::reanalyze_archives(paths, o, rp::CheckRunner{}, out);
  } catch (const rlrepro::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Reanalysis, AFolderThatNamesNoPaperOrAnEmptyArchiveIsRefused) {
  const fs::path tmp = rlrepro::testing::fresh_temp_dir("rlrepro_reanalysis");
  rp::EnginePaths paths = rp::default_paths(rp::locate_source_dir());
  paths.results = tmp / "results";
  paths.reports = tmp / "reports";
  rp::ReanalysisOptions o;
  o.archive = tmp / "archive";
  EXPECT_NE(error_of(paths, o).find("no run archive at"), std::string::npos);
  fs::create_directories(o.archive / "short");
  EXPECT_NE(error_of(paths, o).find("nothing archived under"), std::string::npos);
  fs::create_directories(o.archive / "short" / "no-such-paper" / "0123456789abcdef");
  const std::string e = error_of(paths, o);
  EXPECT_NE(e.find("no-such-paper names no paper; papers: "), std::string::npos) << e;
  EXPECT_NE(e.find("spac"), std::string::npos) << e;
  o.budget = "smoke";  // the bad folder is under short: nothing is archived for smoke
  EXPECT_NE(error_of(paths, o).find("nothing archived under " + o.archive.string() + " for budget smoke"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(paths.results));  // refused before anything was analysed
  fs::remove_all(tmp);
}

}  // namespace
