#pragma once
// Runs tests/stats/scipy_reference.py under Debian's /usr/bin/python3 (which has SciPy) on a batch
// of cases and returns its JSON answer. When the interpreter or SciPy is missing, the reason is
// returned instead so the test can GTEST_SKIP visibly.
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

namespace rlrepro::stats::testing {

// Either SciPy's answer or why there is none.
std::variant<nlohmann::json, std::string> run_scipy_reference(const nlohmann::json& request);

}  // namespace rlrepro::stats::testing

// Skips the calling test (with the reason) when SciPy is unavailable; otherwise binds `answer`.
#define RLREPRO_SCIPY_OR_SKIP(answer, request)                                              \
  auto answer##_or_reason = ::rlrepro::stats::testing::run_scipy_reference(request);        \
  if (std::holds_alternative<std::string>(answer##_or_reason))                              \
    GTEST_SKIP() << "SciPy reference unavailable: " << std::get<std::string>(answer##_or_reason); \
  const nlohmann::json& answer = std::get<nlohmann::json>(answer##_or_reason)
