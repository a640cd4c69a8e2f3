// Status and StatusOr<T>: the result of anything that depends on input
// (files, packets, devices, flags). Data paths return these instead of
// throwing; apps turn a bad Status into one error line and an exit code.
//
// Three kinds of failure are kept apart, after Ceres Solver:
//   - bad input or configuration → a Status with a code and a message that
//     names the violated constraint;
//   - programmer error → MIMIC_CHECK (aborts with file:line);
//   - numerical failure → the caller's own `bool`/Status, never an abort.
//
// Thread-safety: values; safe to copy across threads.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace mimic {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,   // a caller-supplied value is out of range or malformed
  kNotFound,          // a file, device or named thing does not exist
  kCorrupt,           // stored or received bytes fail validation
  kUnsupported,       // valid but a version/feature we do not handle
  kUnavailable,       // a resource is busy or unreachable right now
  kIoError,           // the OS refused a read/write/open
  kInternal,          // a bug or an impossible state reached through input
  kUnusableInput,     // readable input without what the job needs (no face to calibrate on)
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "corrupt: profile.bin: truncated view 2" — the one line users see.
  std::string ToString() const;

  // Returns a copy whose message is "context: message", for adding the file
  // name or stage as an error travels up.
  Status WithContext(const std::string& context) const;

  friend bool operator==(const Status& a, const Status& b) {
    return a.code_ == b.code_ && a.message_ == b.message_;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status Corrupt(std::string m) { return {StatusCode::kCorrupt, std::move(m)}; }
inline Status Unsupported(std::string m) { return {StatusCode::kUnsupported, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status UnusableInput(std::string m) { return {StatusCode::kUnusableInput, std::move(m)}; }

// For a program whose command line has been checked: a later stage that
// refuses a value it was handed (kInvalidArgument) was refusing something
// derived from the input's content — a calibration clip with too few
// frames to fit — a runtime failure (exit 1), not a usage error (exit 2).
// Other codes pass unchanged.
inline Status AsInputFailure(const Status& s) {
  if (s.code() != StatusCode::kInvalidArgument) return s;
  return UnusableInput(s.message());
}

[[noreturn]] void CheckFailed(const char* file, int line, const char* expr);

// Programmer errors only; never for input validation.
#define MIMIC_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::mimic::CheckFailed(__FILE__, __LINE__, #cond))

// A value or the Status explaining why there is none.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    MIMIC_CHECK(!status_.ok());  // an OK StatusOr must carry a value
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }

  const T& value() const& {
    MIMIC_CHECK(ok());
    return *value_;
  }
  T& value() & {
    MIMIC_CHECK(ok());
    return *value_;
  }
  T&& value() && {
    MIMIC_CHECK(ok());
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace mimic

// Early return of a failed Status from a function returning Status or StatusOr.
#define MIMIC_RETURN_IF_ERROR(expr)             \
  do {                                          \
    ::mimic::Status mimic_status_ = (expr);     \
    if (!mimic_status_.ok()) return mimic_status_; \
  } while (0)

#define MIMIC_CONCAT_INNER_(a, b) a##b
#define MIMIC_CONCAT_(a, b) MIMIC_CONCAT_INNER_(a, b)
// MIMIC_ASSIGN_OR_RETURN(auto x, FunctionReturningStatusOr());
#define MIMIC_ASSIGN_OR_RETURN(lhs, expr)                                    \
  auto MIMIC_CONCAT_(mimic_or_, __LINE__) = (expr);                          \
  if (!MIMIC_CONCAT_(mimic_or_, __LINE__).ok())                              \
    return MIMIC_CONCAT_(mimic_or_, __LINE__).status();                      \
  lhs = std::move(MIMIC_CONCAT_(mimic_or_, __LINE__)).value()
