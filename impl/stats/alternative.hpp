#pragma once
// Which side a hypothesis test looks at, with scipy's spellings ("two-sided", "greater", "less"):
// "greater" means the alternative is that the first sample's location exceeds the second's.
#include <string>
#include <string_view>

namespace rlrepro::stats {

enum class Alternative { two_sided, greater, less };

Alternative parse_alternative(std::string_view name);  // fails naming the accepted spellings
std::string to_string(Alternative alternative);

}  // namespace rlrepro::stats
