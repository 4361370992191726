// The archive walk of `rlrepro reanalyze` refuses what it cannot rebuild, before analysing anything:
// an archive folder that names no paper (with the papers listed), no budget of its paper, or holds no
// run; an archive with nothing in it (for the budget asked); a results folder with earlier results. The rebuild itself is tested end to end on the smoke archive
// (e2e/archive_reanalysis_test.cpp).
#include "replicate/reanalysis.hpp"

#include <sstream>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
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

TEST(Reanalysis, WhatCannotBeRebuiltIsRefusedBeforeAnythingIsAnalysed) {
  const fs::path tmp = rlrepro::testing::fresh_temp_dir("rlrepro_reanalysis");
  rp::EnginePaths paths = rp::default_paths(rp::locate_source_dir());
  paths.results = tmp / "results";
  paths.reports = tmp / "reports";
  rp::ReanalysisOptions o;
  o.archive = tmp / "archive";
  EXPECT_NE(error_of(paths, o).find("no run archive at"), std::string::npos);
  fs::create_directories(o.archive / "short");
  EXPECT_NE(error_of(paths, o).find("nothing archived under"), std::string::npos);
  // An archive folder must name a paper, a budget of that paper, and hold a run.
  fs::create_directories(o.archive / "short" / "no-such-paper" / "0123456789abcdef");
  std::string e = error_of(paths, o);
  EXPECT_NE(e.find("no-such-paper names no paper; papers: "), std::string::npos) << e;
  EXPECT_NE(e.find("spac"), std::string::npos) << e;
  fs::remove_all(o.archive / "short");
  fs::create_directories(o.archive / "no-such-budget" / "spac" / "0123456789abcdef");
  e = error_of(paths, o);
  EXPECT_NE(e.find("no-such-budget/spac names no budget of spac"), std::string::npos) << e;
  fs::remove_all(o.archive / "no-such-budget");
  fs::create_directories(o.archive / "smoke" / "spac");
  e = error_of(paths, o);
  EXPECT_NE(e.find("smoke/spac holds no run"), std::string::npos) << e;
  o.budget = "short";  // only smoke is archived
  EXPECT_NE(error_of(paths, o).find("nothing archived under " + o.archive.string() + " for budget short"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(paths.results));  // refused before anything was analysed
  // Earlier results would enter the pages (an execution record, a baselines result, index rows).
  fs::create_directories(paths.results / "eac" / "short");
  e = error_of(paths, o);
  EXPECT_NE(e.find("is not empty; give an empty one"), std::string::npos) << e;
  fs::remove_all(tmp);
}

// Pages a reanalysis does not write are named, once each; short and full share reports/<paper>.md, so
// rebuilding spac at short covers that page whatever budget wrote it.
TEST(Reanalysis, PagesWithoutAnArchiveAreNamedOnce) {
  const fs::path tmp = rlrepro::testing::fresh_temp_dir("rlrepro_reanalysis_pages");
  rp::EnginePaths paths = rp::default_paths(rp::locate_source_dir());
  paths.reports = tmp / "reports";
  fs::create_directories(paths.reports / "smoke");
  for (const char* page : {"spac.md", "eac.md", "smoke/spac.md"}) rlrepro::write_file_atomic(paths.reports / page, "x\n");
  EXPECT_EQ(rp::reports_without_archive(paths, {{"spac", "short"}}), (std::vector<std::string>{"eac.md", "smoke/spac.md"}));
  EXPECT_EQ(rp::reports_without_archive(paths, {{"spac", "short"}, {"spac", "smoke"}, {"eac", "full"}}),
            std::vector<std::string>{});
  fs::remove_all(tmp);
}

}  // namespace
