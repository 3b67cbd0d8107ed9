// Errors: configuration errors at load time are exceptions naming the file,
// line, element and value; run-time outcomes are values (status + reason).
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

/// Precondition that prints the offending values (after Drake's DRAKE_THROW_UNLESS).
#define AERONDT_THROW_UNLESS(cond, ...)                                         \
  do {                                                                          \
    if (!(cond)) {                                                              \
      std::ostringstream aerondt_msg_;                                          \
      aerondt_msg_ << "precondition failed: " #cond " at " << __FILE__ << ':'   \
                   << __LINE__ << ';';                                          \
      ::aerondt::detail::appendValues(aerondt_msg_, __VA_ARGS__);               \
      throw std::invalid_argument(aerondt_msg_.str());                          \
    }                                                                           \
  } while (false)
