// Errors: configuration errors at load time are exceptions naming the file,
// line, element and value (ConfigError); broken preconditions throw through
// AERONDT_THROW_UNLESS; run-time outcomes are values (Status / Result<T> in
// core/status.hpp).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace aerondt {

/// A bad file, element, attribute or value found while loading.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string what)
      : std::runtime_error(format(file, line, what)), file_(std::move(file)), line_(line) {}
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    std::ostringstream s;
    s << (file.empty() ? "<input>" : file);
    if (line > 0) s << ':' << line;
    s << ": " << what;
    return s.str();
  }
  std::string file_;
  int line_;
};

namespace detail {
inline void appendValues(std::ostringstream&) {}
template <class T, class... R>
void appendValues(std::ostringstream& s, const T& v, const R&... rest) {
  s << ' ' << v;
  appendValues(s, rest...);
}
}  // namespace detail

}  // namespace aerondt

/// The one precondition check of the SDK (after Drake's DRAKE_THROW_UNLESS):
/// an argument check at an API boundary, a programming error when it fails.
/// Throws std::invalid_argument "precondition failed: <cond> at <file>:<line>;"
/// followed by the given values, space separated, e.g.
///   AERONDT_THROW_UNLESS(rate_hz > 0, "module", name, "rate_hz", rate_hz);
/// Not for bad input files (ConfigError) nor run-time outcomes (Status).
#define AERONDT_THROW_UNLESS(cond, ...)                                         \
  do {                                                                          \
    if (!(cond)) {                                                              \
      std::ostringstream aerondt_msg_;                                          \
      aerondt_msg_ << "precondition failed: " #cond " at " << __FILE__ << ':'   \
                   << __LINE__ << ';';                                          \
      ::aerondt::detail::appendValues(aerondt_msg_ __VA_OPT__(, ) __VA_ARGS__); \
      throw std::invalid_argument(aerondt_msg_.str());                          \
    }                                                                           \
  } while (false)
