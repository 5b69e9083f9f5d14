// SPDX-License-Identifier: Apache-2.0
#pragma once
// A value or the sentence that says why there is none. Factories and boundary parsers return
// this instead of throwing or half-constructing (the MuJoCo `Create()` habit).

#include <string>
#include <utility>
#include <variant>

namespace adom {

/// What kind of failure an Error is; the server maps each to one gRPC status (server/status.h).
enum class ErrorCode {
  kInvalidArgument,     // the caller's input is wrong: fix it and retry
  kNotFound,            // no such box, session, selector or file
  kFailedPrecondition,  // valid input, wrong state (a box already removed, an arm not homed)
  kUnavailable,         // a device or service is gone for now: retry later
  kResourceExhausted,   // over a declared limit (memory, frame size): ask for less
  kInternal,            // our bug or a library's failure
};

struct Error {
  std::string message;
  ErrorCode code = ErrorCode::kInvalidArgument;
};

template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const std::string& error() const { return std::get<Error>(v_).message; }
  ErrorCode code() const { return std::get<Error>(v_).code; }
  const Error& failure() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace adom
