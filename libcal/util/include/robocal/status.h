// Error handling, as fixed in docs/conventions.md ("Errors").
//
// Programmer errors (a violated precondition inside the library) use
// ROBOCAL_CHECK, which throws std::logic_error. Expected failures (a bad file,
// a target not found, an adjustment that did not converge) return a Status or
// a StatusOr<T> whose message names the file, the field and what was expected,
// e.g. "scene.json: stations[0].captures[3].joints_deg: expected an array of 6 numbers".
#pragma once

#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace robocal {

// A message collapsed to one line: "\n" becomes "; ", "\r" is dropped (the
// CLI prints every failure as one line).
inline std::string SingleLine(const std::string& message) {
  std::string line;
  line.reserve(message.size());
  for (const char c : message) {
    if (c == '\n') {
      line += "; ";
    } else if (c != '\r') {
      line += c;
    }
  }
  return line;
}

class Status {
 public:
  Status() = default;  // OK.
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message), false); }

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }

  // Prepends context, e.g. the file name: "scene.json: " + message.
  Status WithPrefix(const std::string& prefix) const {
    return ok_ ? *this : Status(prefix + message_, false);
  }

 private:
  Status(std::string message, bool ok) : ok_(ok), message_(std::move(message)) {}
  bool ok_ = true;
  std::string message_;
};

// Either a value or an error Status.
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design.
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok()) throw std::logic_error("StatusOr constructed from an OK status");
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

  const T& value() const& { CheckValue(); return *value_; }
  T& value() & { CheckValue(); return *value_; }
  T&& value() && { CheckValue(); return std::move(*value_); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  void CheckValue() const {
    if (!value_) throw std::logic_error("StatusOr::value() on error: " + status_.message());
  }
  Status status_;
  std::optional<T> value_;
};

}  // namespace robocal

// Throws std::logic_error with file:line and the streamed message when
// `condition` is false. For programmer errors only, never for bad input.
#define ROBOCAL_CHECK(condition, message)                                      \
  do {                                                                         \
    if (!(condition)) {                                                        \
      std::ostringstream robocal_check_stream_;                                \
      robocal_check_stream_ << __FILE__ << ":" << __LINE__                     \
                            << ": check failed: " #condition ": " << message;  \
      throw std::logic_error(robocal_check_stream_.str());                     \
    }                                                                          \
  } while (false)

// Returns early from a function returning Status or StatusOr<T>.
#define ROBOCAL_RETURN_IF_ERROR(expr)            \
  do {                                           \
    ::robocal::Status robocal_status_ = (expr);  \
    if (!robocal_status_.ok()) return robocal_status_; \
  } while (false)
