// The one way the SDK reports an outcome: aerondt::Status (a code plus a
// human reason) and aerondt::Result<T> (a value, or the non-ok Status saying
// why there is none). Every interface uses them: a call that only succeeds or
// fails returns a Status, a call that produces one value returns a Result<T>,
// and a call that also hands back figures on failure (a planner's time, a map
// load's counts) returns a struct with a `Status status` member and `ok()`.
// Exceptions stay for load-time configuration errors (ConfigError) and broken
// preconditions (AERONDT_THROW_UNLESS), see core/error.hpp.
//
//   aerondt::Status Tank::dispense(double ml) {
//     if (!(ml > 0)) return aerondt::Status::invalidInput("volume " + std::to_string(ml) + " ml");
//     if (ml > left_ml_) return aerondt::Status::unavailable("couplant tank empty");
//     left_ml_ -= ml;
//     return {};                                    // ok
//   }
//
//   aerondt::Result<double> readGain(const std::string& text);  // value or status
//   auto g = readGain("2.5");
//   if (!g.ok()) std::cerr << g.status().toString() << "\n";   // "invalid_input: ..."
//   else use(*g);
#pragma once

#include "aerondt/core/error.hpp"

#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace aerondt {

/// What happened. General enough for every interface; the planning codes
/// follow OMPL's PlannerStatus (an approximate solution is NoSolution).
enum class StatusCode : unsigned char {
  Ok = 0,
  InvalidInput,  ///< bad argument or data: not finite, out of range, malformed file content
  InvalidStart,  ///< planning: the start is in collision, outside the map or not finite
  InvalidGoal,   ///< planning: the goal (target) is in collision, outside the map or unreachable
  Timeout,       ///< the deadline expired before a result
  NoSolution,    ///< the search gave up, or found only an approximate solution
  IoError,       ///< a file or library is missing, unreadable or unwritable
  Unavailable,   ///< something needed is absent: no map, no target, couplant tank empty
  Aborted,       ///< stopped short by a limit or fault: a guard, a force limit, lost contact
  Cancelled,     ///< stopped on request: the user, a halt
  Internal,      ///< a bug or an unexpected exception
};

/// Stable lower-case name ("ok", "invalid_input", "no_solution", ...), for logs and reports.
[[nodiscard]] constexpr const char* toString(StatusCode c) {
  switch (c) {
    case StatusCode::Ok: return "ok";
    case StatusCode::InvalidInput: return "invalid_input";
    case StatusCode::InvalidStart: return "invalid_start";
    case StatusCode::InvalidGoal: return "invalid_goal";
    case StatusCode::Timeout: return "timeout";
    case StatusCode::NoSolution: return "no_solution";
    case StatusCode::IoError: return "io_error";
    case StatusCode::Unavailable: return "unavailable";
    case StatusCode::Aborted: return "aborted";
    case StatusCode::Cancelled: return "cancelled";
    case StatusCode::Internal: return "internal";
  }
  return "unknown";
}

/// A code and, unless ok, the reason a user can act on (names the file, the
/// value, the limit). Default-constructed: ok. Copying is cheap when ok (no
/// allocation), so hot paths may return it.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string reason) : code_(code), reason_(std::move(reason)) {}

  [[nodiscard]] static Status success() { return {}; }
  [[nodiscard]] static Status invalidInput(std::string why) {
    return {StatusCode::InvalidInput, std::move(why)};
  }
  [[nodiscard]] static Status invalidStart(std::string why) {
    return {StatusCode::InvalidStart, std::move(why)};
  }
  [[nodiscard]] static Status invalidGoal(std::string why) {
    return {StatusCode::InvalidGoal, std::move(why)};
  }
  [[nodiscard]] static Status timeout(std::string why) {
    return {StatusCode::Timeout, std::move(why)};
  }
  [[nodiscard]] static Status noSolution(std::string why) {
    return {StatusCode::NoSolution, std::move(why)};
  }
  [[nodiscard]] static Status ioError(std::string why) {
    return {StatusCode::IoError, std::move(why)};
  }
  [[nodiscard]] static Status unavailable(std::string why) {
    return {StatusCode::Unavailable, std::move(why)};
  }
  [[nodiscard]] static Status aborted(std::string why) {
    return {StatusCode::Aborted, std::move(why)};
  }
  [[nodiscard]] static Status cancelled(std::string why) {
    return {StatusCode::Cancelled, std::move(why)};
  }
  [[nodiscard]] static Status internal(std::string why) {
    return {StatusCode::Internal, std::move(why)};
  }

  [[nodiscard]] bool ok() const { return code_ == StatusCode::Ok; }
  [[nodiscard]] StatusCode code() const { return code_; }
  /// Why it is not ok; empty when ok.
  [[nodiscard]] const std::string& reason() const { return reason_; }
  /// "ok", or "<code>: <reason>" (e.g. "timeout: no path found within 1 s").
  [[nodiscard]] std::string toString() const {
    if (ok()) return "ok";
    std::string s = aerondt::toString(code_);
    if (!reason_.empty()) s += ": " + reason_;
    return s;
  }

  bool operator==(const Status&) const = default;

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string reason_;
};

inline std::ostream& operator<<(std::ostream& os, StatusCode c) {
  return os << toString(c);
}
inline std::ostream& operator<<(std::ostream& os, const Status& s) {
  return os << s.toString();
}

/// A value, or the non-ok Status saying why there is none. Built implicitly
/// from either; value(), * and -> require ok() (AERONDT_THROW_UNLESS).
template <class T>
class [[nodiscard]] Result {
  static_assert(!std::is_same_v<std::decay_t<T>, Status>, "Result<Status>: return a Status");

 public:
  using value_type = T;

  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}
  /// `status` must not be ok: an ok Result has a value.
  Result(Status status) : v_(std::in_place_index<1>, std::move(status)) {
    AERONDT_THROW_UNLESS(!std::get<1>(v_).ok(),
                         "Result<T> built from an ok Status without a value");
  }

  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  /// Ok, or the reason there is no value.
  [[nodiscard]] Status status() const { return ok() ? Status{} : std::get<1>(v_); }

  [[nodiscard]] T& value() & { return std::get<0>(checked()); }
  [[nodiscard]] const T& value() const& { return std::get<0>(checked()); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(checked())); }
  /// The value, or `fallback` when not ok.
  template <class U>
  [[nodiscard]] T value_or(U&& fallback) const& {
    return ok() ? std::get<0>(v_) : static_cast<T>(std::forward<U>(fallback));
  }

  [[nodiscard]] T& operator*() & { return value(); }
  [[nodiscard]] const T& operator*() const& { return value(); }
  [[nodiscard]] T&& operator*() && { return std::move(*this).value(); }
  [[nodiscard]] T* operator->() { return &value(); }
  [[nodiscard]] const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status>& checked() {
    AERONDT_THROW_UNLESS(ok(), "Result<T>::value() without a value:", std::get<1>(v_).toString());
    return v_;
  }
  const std::variant<T, Status>& checked() const {
    AERONDT_THROW_UNLESS(ok(), "Result<T>::value() without a value:", std::get<1>(v_).toString());
    return v_;
  }
  std::variant<T, Status> v_;
};

}  // namespace aerondt
