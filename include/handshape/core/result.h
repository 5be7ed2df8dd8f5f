#pragma once
// Result<T>: the error channel for untrusted input (files, database rows, HTTP
// bodies). Programmer errors use HANDSHAPE_ASSERT instead (core/assert.h).

#include "handshape/core/assert.h"

#include <string>
#include <utility>
#include <variant>

namespace handshape {

/// A human-readable reason why an operation on external input failed. The
/// message names what is wrong ("index.bend: expected a number, got string").
struct Error {
  std::string message;
};

/// Either a value or an Error. Accessing the wrong alternative is a programmer
/// error and asserts.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : storage_(std::move(error)) {}  // NOLINT

  bool ok() const { return storage_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const T& value() const& {
    HANDSHAPE_ASSERT(ok(), "Result::value() on an error");
    return std::get<0>(storage_);
  }
  T& value() & {
    HANDSHAPE_ASSERT(ok(), "Result::value() on an error");
    return std::get<0>(storage_);
  }
  T&& value() && {
    HANDSHAPE_ASSERT(ok(), "Result::value() on an error");
    return std::get<0>(std::move(storage_));
  }
  const std::string& error() const {
    HANDSHAPE_ASSERT(!ok(), "Result::error() on a value");
    return std::get<1>(storage_).message;
  }

 private:
  std::variant<T, Error> storage_;
};

/// Result of an operation that yields nothing on success.
struct Ok {};
using Status = Result<Ok>;

}  // namespace handshape
