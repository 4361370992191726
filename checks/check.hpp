#pragma once
// An analytical check: a named claim with an expected value from a closed form, a brute force or an
// independent computation, the measured value, and the tolerance that decides pass/fail. A check is
// made of parts (one comparison each); it passes when every part passes.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rlrepro::checks {

struct CheckPart {
  std::string what;       // one phrase: what is compared, and where the expected value comes from
  nlohmann::json expected;
  nlohmann::json measured;
  double tolerance = 0.0;
  bool pass = false;
};

struct CheckResult {
  std::string name;
  std::string claim;  // one sentence
  std::vector<CheckPart> parts;
  nlohmann::json detail = nlohmann::json::object();  // reported figures that decide nothing
  bool pass() const;

  // |measured - expected| <= tolerance.
  void near(const std::string& what, double expected, double measured, double tolerance);
  // lo - tolerance <= measured <= hi + tolerance; expected is reported as {"min": lo, "max": hi}.
  void within(const std::string& what, double lo, double hi, double measured, double tolerance);
  // measured <= bound + tolerance; expected is reported as {"max": bound}.
  void at_most(const std::string& what, double bound, double measured, double tolerance);
  // measured >= bound - tolerance; expected is reported as {"min": bound}.
  void at_least(const std::string& what, double bound, double measured, double tolerance);
  // A yes/no fact.
  void holds(const std::string& what, bool measured);
};

// {name, claim, expected, measured, tolerance, pass, parts, detail}; expected/measured/tolerance
// are objects keyed by part.
nlohmann::json to_json(const CheckResult& r);
std::string to_text(const CheckResult& r);

struct CheckInfo {
  std::string name;
  std::string claim;
  std::function<CheckResult()> run;
};

const std::vector<CheckInfo>& all_checks();
const CheckInfo& find_check(const std::string& name);  // throws Error listing the names
// An empty result carrying the registered name and claim.
CheckResult begin_check(const std::string& name);

}  // namespace rlrepro::checks
