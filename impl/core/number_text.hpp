#pragma once
// The shortest text that parses back to the same double: "0.001", "4999.2", "1e+09". Used wherever a
// number a person wrote (a --set value, a paper's figure) is shown again, so 4999.2 does not come
// back as 4999.1999999999998.
#include <charconv>
#include <cstdio>
#include <string>

namespace rlrepro {

inline std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Seventeen significant digits ("%.17g"): the fixed-width text of curve.csv and the env tools'
// CSVs, which round-trips like number_text but keeps the files' historical form (a shorter form
// would change every committed curve's bytes, not its numbers).
inline std::string number_text_17g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace rlrepro
