#include "tabular/mdp.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tabular/generators.hpp"

namespace rlrepro::tabular {
namespace {

nlohmann::json two_state() {
  return nlohmann::json::parse(R"({"states": 2, "actions": 1, "gamma": 0.5,
    "P": [[[0.25, 0.75]], [[1.0, 0.0]]], "R": [[1.0], [-2.0]]})");
}

std::string error_of(const nlohmann::json& j) {
  try {
    mdp_from_json(j);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Mdp, JsonRoundTrip) {
  const Mdp m = mdp_from_json(two_state());
  EXPECT_EQ(m.states, 2);
  EXPECT_EQ(m.P(0, 0, 1), 0.75);
  EXPECT_EQ(m.R(1, 0), -2.0);
  const Mdp back = mdp_from_json(to_json(m));
  EXPECT_EQ(back.transition, m.transition);
  EXPECT_EQ(back.reward, m.reward);
  EXPECT_EQ(back.gamma, m.gamma);
}

TEST(Mdp, RowNotSummingToOneNamesStateAndAction) {
  auto j = two_state();
  j["P"][1][0][0] = 0.9;
  const std::string e = error_of(j);
  EXPECT_NE(e.find("P[1][0]"), std::string::npos) << e;
  EXPECT_NE(e.find("sums to"), std::string::npos) << e;
}

TEST(Mdp, ValidationNamesTheOffendingField) {
  auto neg = two_state();
  neg["P"][0][0] = {1.25, -0.25};
  EXPECT_NE(error_of(neg).find("P[0][0][1]"), std::string::npos) << error_of(neg);
  auto gamma = two_state();
  gamma["gamma"] = 1.0;
  EXPECT_NE(error_of(gamma).find("gamma"), std::string::npos);
  auto shape = two_state();
  shape["P"][1] = {{1.0}};
  EXPECT_NE(error_of(shape).find("P[1][0] has length 1, expected 2"), std::string::npos) << error_of(shape);
  auto rshape = two_state();
  rshape["R"] = {{1.0}};
  EXPECT_NE(error_of(rshape).find("R has length 1"), std::string::npos) << error_of(rshape);
  auto missing = two_state();
  missing.erase("R");
  EXPECT_NE(error_of(missing).find("missing field 'R'"), std::string::npos);
  auto text = two_state();
  text["P"][0][0][0] = "a";
  EXPECT_NE(error_of(text).find("P[0][0][0] must be a number"), std::string::npos) << error_of(text);
}

TEST(Mdp, FileRoundTripAndBadFileNamesThePath) {
  const auto dir = std::filesystem::temp_directory_path() / "rlrepro_tabular_test";
  std::filesystem::create_directories(dir);
  const Mdp m = make_garnet(4, 2, 2, 3);
  save_mdp(dir / "g.json", m);
  EXPECT_EQ(load_mdp(dir / "g.json").transition, m.transition);
  write_file_atomic(dir / "bad.json", "{not json");
  try {
    load_mdp(dir / "bad.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Generators, ChainIsDeterministicWithBlockedEnds) {
  const Mdp c = make_chain(4);
  EXPECT_EQ(c.P(0, 0, 0), 1.0);  // left at the left end stays
  EXPECT_EQ(c.P(3, 2, 3), 1.0);  // right at the right end stays
  EXPECT_EQ(c.P(1, 2, 2), 1.0);
  EXPECT_EQ(c.R(2, 2), 1.0);     // lands in the right-most state
  EXPECT_EQ(c.R(2, 0), 0.0);
}

TEST(Generators, GridSlipSpreadsMassAsDefined) {
  // 3x3, slip 0.5, from the centre (state 4) action 'up': 1 - slip + slip/5 to the cell above,
  // slip/5 to each other neighbour and to the centre itself (the 'stay' action).
  const Mdp g = make_grid(3, 3, 0.5);
  EXPECT_DOUBLE_EQ(g.P(4, 1, 1), 0.5 + 0.1);
  EXPECT_DOUBLE_EQ(g.P(4, 1, 7), 0.1);
  EXPECT_DOUBLE_EQ(g.P(4, 1, 4), 0.1);
  // Corner (0,0), 'left': the wall keeps it in place, plus the slipped stay/up/left.
  EXPECT_DOUBLE_EQ(g.P(0, 3, 0), 0.5 + 0.3);
  const Mdp t = make_grid(3, 3, 0.0, 0.9, true);
  EXPECT_EQ(t.P(0, 3, 2), 1.0);  // torus: left of (0,0) is (2,0)
}

TEST(Generators, GarnetHasExactBranchingAndIsSeeded) {
  const Mdp a = make_garnet(20, 3, 4, 9), b = make_garnet(20, 3, 4, 9), c = make_garnet(20, 3, 4, 10);
  EXPECT_EQ(a.transition, b.transition);
  EXPECT_NE(a.transition, c.transition);
  for (int s = 0; s < 20; ++s)
    for (int k = 0; k < 3; ++k) {
      int support = 0;
      for (int n = 0; n < 20; ++n) support += a.P(s, k, n) > 0.0;
      EXPECT_EQ(support, 4);
    }
  EXPECT_THROW(make_garnet(3, 2, 4, 1), Error);
}

}  // namespace
}  // namespace rlrepro::tabular
