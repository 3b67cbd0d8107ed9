// Helpers for error messages: the closest known name ("did you mean") and
// a comma separated list of what was expected.
#pragma once

#include <string>
#include <vector>

namespace aerondt::mission::detail {

/// Closest candidate within a small edit distance, or "" if none is close.
[[nodiscard]] std::string closest(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c" (or "none").
[[nodiscard]] std::string joinNames(const std::vector<std::string>& names);

}  // namespace aerondt::mission::detail
