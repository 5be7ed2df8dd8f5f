#pragma once
// Private helpers shared by the JSON readers in src/formats: text → json
// (handshape/formats/json_text.h) and the non-finite literals some writers
// emit. The checks of values and members are handshape/formats/json_read.h.

#include "handshape/core/result.h"
#include "handshape/formats/json_text.h"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace handshape::detail {

/// parseJson (handshape/formats/json_text.h), and: Python's json module
/// writes NaN, Infinity and -Infinity, which are not JSON; with
/// `mark_non_finite` they are read as the strings "NaN", "Infinity",
/// "-Infinity" so that a reader can report *where* they are (see
/// nonFiniteLiteral); otherwise they are a syntax error.
Result<nlohmann::json> parseJsonText(std::string_view text, bool mark_non_finite = false);

/// True if `value` is one of the strings parseJsonText substitutes for
/// non-finite literals.
bool isNonFiniteMarker(const nlohmann::json& value);

/// typeName (handshape/formats/json_text.h), for the readers that name it
/// detail::typeName.
using handshape::typeName;

}  // namespace handshape::detail
