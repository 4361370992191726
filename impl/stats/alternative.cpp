#include "stats/alternative.hpp"

#include "core/error.hpp"

namespace rlrepro::stats {

Alternative parse_alternative(std::string_view name) {
  if (name == "two-sided") return Alternative::two_sided;
  if (name == "greater") return Alternative::greater;
  if (name == "less") return Alternative::less;
  fail("unknown alternative '", name, "' (expected two-sided, greater or less)");
}

std::string to_string(Alternative alternative) {
  switch (alternative) {
    case Alternative::two_sided: return "two-sided";
    case Alternative::greater: return "greater";
    case Alternative::less: return "less";
  }
  return "?";
}

}  // namespace rlrepro::stats
