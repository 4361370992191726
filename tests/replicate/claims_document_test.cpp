// claims.json's one reader (replicate/claims_document.hpp): a file that breaks the contract is an
// error naming the field's path, never a report of zeros; nullable numbers and open regions keep
// their meaning through the file. The round trip of every row shape that the evaluation builds is
// checked by the claim tests themselves (tests/support/claims_file.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "replicate/claims_document.hpp"
#include "replicate/engine.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace rp = rlrepro::replicate;
using json = nlohmann::json;

namespace {

rp::ClaimsDocument one_row_document() {
  rp::Measurement m;
  m.group = "sac";
  m.algo = "sac";
  m.env = "Hopper-v4";
  m.seeds = {0, 1};
  m.samples = {1.0, 2.0};
  m.mean = 1.5;
  rp::ClaimRow row;
  row.env = "Hopper-v4";
  row.label = "sac > td3";
  row.test = "welch_one_sided";
  row.better = m;
  row.worse = m;
  row.verdict = rp::Verdict::inconclusive;
  row.reason = "not significant";
  row.p = 0.3;
  rp::ClaimResult c;
  c.id = "c1";
  c.says = "SAC beats TD3.";
  c.where = "Fig. 1";
  c.groups = {"sac", "td3"};
  c.rows = {row};
  rp::ClaimsDocument d;
  d.paper = "demo";
  d.title = "Demo";
  d.budget = "short";
  d.claims = {c};
  d.empirical[rp::Verdict::inconclusive] = 1;
  return d;
}

std::string error_of(const json& j) {
  try {
    rp::read_claims_document(j);
  } catch (const rlrepro::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ClaimsDocument, TheReaderNamesAMissingOrMistypedField) {
  const json good = rp::to_json(one_row_document());
  EXPECT_EQ(error_of(good), "no error");
  EXPECT_EQ(rp::to_json(rp::read_claims_document(good)), good);

  json j = good;
  j["claims"][0]["rows"][0]["better"].erase("n");
  EXPECT_NE(error_of(j).find("claims[0] (c1).rows[0].better: missing field \"n\""), std::string::npos) << error_of(j);

  j = good;
  j["claims"][0]["rows"][0]["worse"]["samples"][1] = "x";
  EXPECT_NE(error_of(j).find("claims[0] (c1).rows[0].worse.samples[1]: expected a number"), std::string::npos)
      << error_of(j);

  j = good;
  j["claims"][0]["rows"][0]["verdict"] = "maybe";
  EXPECT_NE(error_of(j).find("claims[0] (c1).rows[0].verdict: unknown verdict \"maybe\""), std::string::npos)
      << error_of(j);

  j = good;
  j["claims"][0]["rows"][0]["better"]["n"] = 3;  // two samples
  EXPECT_NE(error_of(j).find("rows[0].better.n: 3 but 2 samples"), std::string::npos) << error_of(j);

  j = good;
  j.erase("rows_tested");
  EXPECT_NE(error_of(j).find("the document: missing field \"rows_tested\""), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(j).find("rerun `rlrepro analyze`"), std::string::npos) << error_of(j);

  j = good;
  j["summary"]["empirical"] = {{"proven", 1}};
  EXPECT_NE(error_of(j).find("summary.empirical.proven: unknown verdict \"proven\""), std::string::npos) << error_of(j);
}

TEST(ClaimsDocument, NullableNumbersAreNullInTheFileAndNaNWhenRead) {
  rp::ClaimsDocument d = one_row_document();
  d.claims[0].rows[0].p = std::numeric_limits<double>::quiet_NaN();
  d.claims[0].rows[0].power = std::numeric_limits<double>::infinity();
  const json j = json::parse(rp::to_json(d).dump());
  EXPECT_TRUE(j["claims"][0]["rows"][0]["p"].is_null());
  EXPECT_TRUE(j["claims"][0]["rows"][0]["power"].is_null());
  EXPECT_FALSE(j["claims"][0]["rows"][0].contains("p_opposite"));  // absent stays absent
  const rp::ClaimsDocument back = rp::read_claims_document(j);
  ASSERT_TRUE(back.claims[0].rows[0].p.has_value());
  EXPECT_TRUE(std::isnan(*back.claims[0].rows[0].p));
  EXPECT_FALSE(back.claims[0].rows[0].p_opposite.has_value());
}

TEST(ClaimsDocument, AnOpenEquivalenceRegionIsWrittenAsInf) {
  rp::ClaimsDocument d = one_row_document();
  d.claims[0].rows[0].effect = rp::Effect{};
  d.claims[0].rows[0].effect->region = rp::Interval{-5.0, INFINITY};
  const json j = json::parse(rp::to_json(d).dump());
  EXPECT_EQ(j["claims"][0]["rows"][0]["effect"]["region"], (json{-5.0, "inf"}));
  const rp::ClaimsDocument back = rp::read_claims_document(j);
  EXPECT_EQ(back.claims[0].rows[0].effect->region->low, -5.0);
  EXPECT_TRUE(std::isinf(back.claims[0].rows[0].effect->region->high));
}

// A baselines results file that this build cannot read must not stop another paper's report: the
// fidelity section says which file and why, and the report is written.
TEST(ClaimsDocument, AnUnreadableBaselinesFileLeavesTheFidelitySectionSayingWhy) {
  const fs::path tmp = rlrepro::testing::fresh_temp_dir("claims_document_fidelity");
  rp::EnginePaths paths = rp::default_paths(rp::locate_source_dir());
  paths.runs = tmp / "runs";
  paths.results = tmp / "results";
  paths.reports = tmp / "reports";
  rp::ClaimsDocument d = one_row_document();
  d.paper = "spac";
  d.claims.clear();
  fs::create_directories(paths.results / "spac" / "short");
  rlrepro::write_file_atomic(paths.results / "spac" / "short" / "claims.json", rp::to_json(d).dump(2));
  fs::create_directories(paths.results / "baselines" / "short");
  rlrepro::write_file_atomic(paths.results / "baselines" / "short" / "claims.json", "{\"paper\": \"baselines\"}");
  std::ostringstream out;
  const fs::path md = rp::report(paths, "spac", "short", false, out);
  const std::string text = rlrepro::read_file(md);
  EXPECT_NE(text.find("results/baselines/short/claims.json could not be read"), std::string::npos) << text;
  EXPECT_NE(text.find("missing field \"title\""), std::string::npos) << text;
  // The index leaves the file out and says so.
  EXPECT_NE(out.str().find("[report] index: leaving out"), std::string::npos) << out.str();
  fs::remove_all(tmp);
}
