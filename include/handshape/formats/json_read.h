#pragma once
// The JSON-reading toolkit of every reader of untrusted JSON (the handshape/1
// file, landmark JSON, the handshape library, the studio's request bodies):
// checks of one value or member that return a Status/Result whose message
// starts with the path of what is wrong ("thumb.bend: expected a number, got
// string"). Text → json is parseJson and a value's type in a message is
// typeName (json_text.h). A change to how a member
// is checked or worded is made here (docs/architecture.md, "Where to change a
// rule").

#include "handshape/core/result.h"
#include "handshape/formats/json_text.h"  // parseJson, describeJson, typeName

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace handshape {

/// The path of a member in messages: "where.key", or "key" at the top level
/// (empty `where`).
std::string memberPath(const std::string& where, std::string_view key);

/// The first member of `object` (in its own order) whose key is not in
/// `known`, if any.
std::optional<std::string> firstUnknownKey(const nlohmann::json& object,
                                           std::initializer_list<std::string_view> known);

/// Refuses a member not in `known`:
/// "where.key: unknown field (expected one of a, b, c)".
Status rejectUnknown(const nlohmann::json& object, const std::string& where,
                     std::initializer_list<std::string_view> known);

/// A finite number: "path: expected a number, got string" or "path: not a
/// finite number".
Result<double> readFiniteNumber(const nlohmann::json& value, const std::string& path);

/// Reads the optional number object[key] into *out (left alone when absent).
/// Errors name memberPath(where, key).
Status readNumber(const nlohmann::json& object, const char* key, const std::string& where,
                  double* out);

/// Reads the optional string object[key] into *out (left alone when absent):
/// "where.key: expected a string, got number".
Status readString(const nlohmann::json& object, const char* key, const std::string& where,
                  std::string* out);

}  // namespace handshape

/// Returns the error of a Status-valued expression from the enclosing
/// function (which returns a Status or a Result).
#define HANDSHAPE_TRY(expr)                                     \
  do {                                                          \
    if (Status s_ = (expr); !s_.ok()) return Error{s_.error()}; \
  } while (false)
