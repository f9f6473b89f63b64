// Status and Result<T>: how bad input is reported (STYLE.md §5).
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <utility>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/export.h"

namespace choreo::sdk {

/// Success, or an error with a full diagnostic text (object, parameter, bad value, what is allowed,
/// a hint). Cheap to copy when Ok.
class [[nodiscard]] Status {
 public:
  /// The success value.
  static Status Ok() { return Status(); }
  /// An error whose message is shown to the user as it is.
  static Status Error(std::string message) { return Status(std::move(message)); }

  /// True on success.
  bool ok() const { return !message_.has_value(); }
  /// The diagnostic text; empty on success.
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  Status() = default;
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

/// A value or the Status that explains why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  /// Holds a value.
  Result(T value) : value_(std::move(value)), status_(Status::Ok()) {}  // NOLINT: implicit by design
  /// Holds an error; `status` must not be Ok.
  Result(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design
    CHOREO_ASSERT(!status_.ok(), "Result built from an Ok status without a value");
  }

  /// True when a value is held.
  bool ok() const { return value_.has_value(); }
  /// The error (Ok when a value is held).
  const Status& status() const { return status_; }
  /// The value; only when ok().
  T& value() & {
    CHOREO_ASSERT(ok(), "Result::value() on an error");
    return *value_;
  }
  const T& value() const& {
    CHOREO_ASSERT(ok(), "Result::value() on an error");
    return *value_;
  }
  T&& value() && {
    CHOREO_ASSERT(ok(), "Result::value() on an error");
    return std::move(*value_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

/// Thrown by plugin code (inside create or set-up) to report bad input; MakeFactory and the kernel
/// turn it into a Status carrying the same text. Never thrown mid-step.
class CHOREO_SDK_API Error : public std::exception {
 public:
  explicit Error(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

}  // namespace choreo::sdk
