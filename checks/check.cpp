#include "checks/check.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace rlrepro::checks {

bool CheckResult::pass() const {
  if (parts.empty()) return false;  // a check that compared nothing has shown nothing
  for (const auto& p : parts)
    if (!p.pass) return false;
  return true;
}

void CheckResult::near(const std::string& what, double expected, double measured, double tolerance) {
  parts.push_back({what, expected, measured, tolerance, std::abs(measured - expected) <= tolerance});
}

void CheckResult::within(const std::string& what, double lo, double hi, double measured, double tolerance) {
  parts.push_back({what, {{"min", lo}, {"max", hi}}, measured, tolerance,
                   measured >= lo - tolerance && measured <= hi + tolerance});
}

void CheckResult::at_most(const std::string& what, double bound, double measured, double tolerance) {
  parts.push_back({what, {{"max", bound}}, measured, tolerance, measured <= bound + tolerance});
}

void CheckResult::at_least(const std::string& what, double bound, double measured, double tolerance) {
  parts.push_back({what, {{"min", bound}}, measured, tolerance, measured >= bound - tolerance});
}

void CheckResult::holds(const std::string& what, bool measured) {
  parts.push_back({what, true, measured, 0.0, measured});
}

nlohmann::json to_json(const CheckResult& r) {
  nlohmann::json expected = nlohmann::json::object(), measured = nlohmann::json::object(),
                 tolerance = nlohmann::json::object(), parts = nlohmann::json::array();
  for (const auto& p : r.parts) {
    expected[p.what] = p.expected;
    measured[p.what] = p.measured;
    tolerance[p.what] = p.tolerance;
    parts.push_back({{"what", p.what}, {"expected", p.expected}, {"measured", p.measured},
                     {"tolerance", p.tolerance}, {"pass", p.pass}});
  }
  return {{"name", r.name}, {"claim", r.claim}, {"expected", expected}, {"measured", measured},
          {"tolerance", tolerance}, {"pass", r.pass()}, {"parts", parts}, {"detail", r.detail}};
}

std::string to_text(const CheckResult& r) {
  std::ostringstream out;
  out << (r.pass() ? "PASS " : "FAIL ") << r.name << ": " << r.claim << "\n";
  for (const auto& p : r.parts)
    out << "  [" << (p.pass ? "ok" : "FAIL") << "] " << p.what << ": expected " << p.expected.dump()
        << ", measured " << p.measured.dump() << ", tolerance " << p.tolerance << "\n";
  if (!r.detail.empty()) out << "  detail: " << r.detail.dump() << "\n";
  return out.str();
}

const CheckInfo& find_check(const std::string& name) {
  std::string names;
  for (const auto& c : all_checks()) {
    if (c.name == name) return c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  fail("unknown check '", name, "' (known: ", names, ")");
}

CheckResult begin_check(const std::string& name) {
  CheckResult r;
  r.name = name;
  r.claim = find_check(name).claim;
  return r;
}

}  // namespace rlrepro::checks
