#pragma once
// The shortest text that parses back to the same double: "0.001", "4999.2", "1e+09". Used wherever a
// number a person wrote (a --set value, a paper's figure) is shown again, so 4999.2 does not come
// back as 4999.1999999999998.
#include <charconv>
#include <string>

namespace rlrepro {

inline std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace rlrepro
