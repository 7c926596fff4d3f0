// Result types for expected failure (STYLE: "expected failure is a return value").
//
// A Result<T> holds either a value or one human-readable error line. The error
// line names what is wrong (file, key, size) so that a command can print it as
// is. Broken programming contracts are not Results: they are checks.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace vsonar {

// The error side of a Result: one line of text, no trailing newline.
struct Error {
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return checked(); }
  T& value() & { return checked(); }
  T&& value() && { return std::move(checked()); }
  const T& operator*() const& { return checked(); }
  T& operator*() & { return checked(); }
  const T* operator->() const { return &checked(); }
  T* operator->() { return &checked(); }

  // The error line; empty when ok().
  const std::string& error() const {
    static const std::string kNone;
    return ok() ? kNone : std::get<Error>(state_).message;
  }

 private:
  T& checked() {
    if (!ok()) throw std::logic_error("Result::value() on an error: " + error());
    return std::get<T>(state_);
  }
  const T& checked() const {
    if (!ok()) throw std::logic_error("Result::value() on an error: " + error());
    return std::get<T>(state_);
  }

  std::variant<T, Error> state_;
};

// A Result without a value: success or one error line.
using Status = Result<std::monostate>;
inline Status okStatus() { return Status(std::monostate{}); }

}  // namespace vsonar
