// Error handling shared by every module (shared/STYLE.md, "Three kinds of failure"):
//  - a broken precondition (programmer error) throws via PLUMBLINE_CHECK with file:line;
//  - an expected numerical failure is a return value (std::optional, bool, a Report);
//  - an I/O or user-input failure is a Result<T> holding an Error whose message names the
//    file and what is wrong, so that the CLI can print one line and the app can show a dialog.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace plumbline {

// A user-actionable failure: what went wrong, naming the file or input involved.
struct Error {
  std::string message;
};

// Either a value or an Error. Minimal stand-in for C++23 std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  // Access the value; calling these on an error is a programmer error and throws.
  T& value() & { return checked(); }
  const T& value() const& { return const_cast<Result*>(this)->checked(); }
  T&& value() && { return std::move(checked()); }
  T* operator->() { return &checked(); }
  const T* operator->() const { return &const_cast<Result*>(this)->checked(); }
  T& operator*() & { return checked(); }
  const T& operator*() const& { return const_cast<Result*>(this)->checked(); }

  const Error& error() const {
    if (ok()) throw std::logic_error("Result::error() called on a value");
    return std::get<Error>(v_);
  }

 private:
  T& checked() {
    if (!ok())
      throw std::logic_error("Result::value() called on an error: " + std::get<Error>(v_).message);
    return std::get<T>(v_);
  }
  std::variant<T, Error> v_;
};

// Result for operations that return nothing on success.
struct Ok {};
using Status = Result<Ok>;

namespace detail {
[[noreturn]] inline void CheckFailed(const char* file, int line, const char* cond,
                                     const std::string& msg) {
  std::ostringstream s;
  s << file << ":" << line << ": check failed: " << cond;
  if (!msg.empty()) s << ": " << msg;
  throw std::logic_error(s.str());
}
}  // namespace detail

}  // namespace plumbline

// Precondition check for programmer errors; throws std::logic_error with file:line.
#define PLUMBLINE_CHECK(cond, ...)                                                             \
  do {                                                                                         \
    if (!(cond))                                                                               \
      ::plumbline::detail::CheckFailed(__FILE__, __LINE__, #cond, ::std::string{__VA_ARGS__}); \
  } while (0)
