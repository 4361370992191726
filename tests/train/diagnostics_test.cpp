#include <cmath>

#include <gtest/gtest.h>

#include "algos/agent.hpp"
#include "core/error.hpp"

namespace rlrepro {
namespace {

// Values land in the column of their name whatever order they are added in; the means are the
// arithmetic means of what was added since the last reset (1 and 3 -> 2).
TEST(Diagnostics, ValuesLandInTheColumnOfTheirNameInAnyOrder) {
  Diagnostics d({"critic_loss", "actor_loss", "alpha"});
  d.add("alpha", 0.5);
  d.add("critic_loss", 1.0);
  d.add("critic_loss", 3.0);
  EXPECT_EQ(d.mean(d.index("critic_loss")), 2.0);
  EXPECT_EQ(d.mean(d.index("alpha")), 0.5);
  EXPECT_TRUE(std::isnan(d.mean(d.index("actor_loss"))));  // nothing added: NaN, an empty cell
  d.reset();
  EXPECT_TRUE(std::isnan(d.mean(0)));
}

TEST(Diagnostics, AValueWithoutADeclaredColumnIsAnErrorThatNamesIt) {
  Diagnostics d({"loss"});
  try {
    d.add("q_mean", 1.0);
    FAIL() << "an undeclared diagnostic was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("q_mean"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlrepro
