// SPDX-License-Identifier: MIT
// Error reporting for bad input and infeasible problems (exceptions are kept for resource and
// programmer errors). An Error names where the problem is (file:line or element) and what it is.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hexquant {

/// Stable error classes; the CLI maps them to exit codes (see cli/exit_codes.h).
enum class ErrorCode {
  Io,                // file cannot be opened, read or written
  MalformedInput,    // syntax: counts, tokens, indices (exit code 2)
  InvalidInput,      // semantics: non-manifold, non-seamless, inverted tets, ...
  SanitizeFailed,    // the map could not be made exactly seamless
  StageFailed,       // a stage could not produce a valid result (solver failure, ...)
  CheckFailed,       // an independent validator rejected a result
  Usage,             // bad command-line arguments
};
const char* to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::StageFailed;
  std::string message;     // one line: "file:line: what is wrong" or "stage: what is wrong"
  std::vector<int> offending;  // element ids involved (tets, faces, ...), when meaningful
};

/// Value-or-error (std::expected is C++23).
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

inline Error make_error(ErrorCode code, std::string message, std::vector<int> offending = {}) {
  return Error{code, std::move(message), std::move(offending)};
}

}  // namespace hexquant
