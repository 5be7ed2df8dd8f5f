#pragma once
// JSON text → nlohmann::json for every reader of untrusted input (files,
// HTTP bodies, lexicon imports): never throws, never recurses without bound,
// and its errors say where the text is wrong without quoting all of it.

#include "handshape/core/result.h"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace handshape {

/// Arrays and objects nest at most this deep. Every format here needs fewer
/// than 10 levels; the bound keeps recursive code (nlohmann's dump, the
/// readers) from overflowing the stack on hostile input.
inline constexpr int kMaxJsonDepth = 64;

/// Parses JSON text. Never throws. Refuses, with a message naming the line,
/// column and byte (and a short excerpt, never the whole input): syntax
/// errors, a NUL byte (nlohmann would silently stop there), nesting deeper
/// than kMaxJsonDepth, numbers beyond a double (1e999). A key repeated in one
/// object is refused with its path (`thumb.spread`): which one a reader took
/// would otherwise be the parser's choice, not the writer's.
Result<nlohmann::json> parseJson(std::string_view text);

/// A short description of a value for an error message: scalars as JSON
/// (strings cut to 40 characters), arrays and objects by type and size.
/// Bounded in time and output, whatever the value.
std::string describeJson(const nlohmann::json& value);

/// "number", "string", "array", ... for messages.
inline std::string typeName(const nlohmann::json& value) { return value.type_name(); }

}  // namespace handshape
