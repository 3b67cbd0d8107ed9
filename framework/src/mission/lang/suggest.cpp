#include "suggest.hpp"

#include <algorithm>
#include <cctype>

namespace aerondt::mission::detail {
namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 64) return "";
  // A prefix of a unit-suffixed name ("mass" for "mass_kg") is the common slip.
  if (word.size() >= 3) {
    for (const auto& c : candidates)
      if (c.size() > word.size() && c.compare(0, word.size(), word) == 0 && c[word.size()] == '_')
        return c;
  }
  std::string best;
  std::size_t best_d = 3;  // at most two edits, and less than half the word
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < best_d && d * 2 < std::max<std::size_t>(word.size(), 2)) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string joinNames(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace aerondt::mission::detail
