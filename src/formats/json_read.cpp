// The JSON-reading toolkit (handshape/formats/json_read.h).

#include "handshape/formats/json_read.h"

#include <algorithm>
#include <cmath>

namespace handshape {

std::string memberPath(const std::string& where, std::string_view key) {
  return where.empty() ? std::string(key) : where + "." + std::string(key);
}

std::optional<std::string> firstUnknownKey(const nlohmann::json& object,
                                           std::initializer_list<std::string_view> known) {
  for (const auto& item : object.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end()) return item.key();
  return std::nullopt;
}

Status rejectUnknown(const nlohmann::json& object, const std::string& where,
                     std::initializer_list<std::string_view> known) {
  const std::optional<std::string> unknown = firstUnknownKey(object, known);
  if (!unknown) return Ok{};
  std::string list;
  for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
  return Error{memberPath(where, *unknown) + ": unknown field (expected one of " + list + ")"};
}

Result<double> readFiniteNumber(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) return Error{path + ": expected a number, got " + typeName(value)};
  const double d = value.get<double>();
  if (!std::isfinite(d)) return Error{path + ": not a finite number"};
  return d;
}

Status readNumber(const nlohmann::json& object, const char* key, const std::string& where,
                  double* out) {
  const auto it = object.find(key);
  if (it == object.end()) return Ok{};
  Result<double> v = readFiniteNumber(*it, memberPath(where, key));
  if (!v) return Error{v.error()};
  *out = v.value();
  return Ok{};
}

Status readString(const nlohmann::json& object, const char* key, const std::string& where,
                  std::string* out) {
  const auto it = object.find(key);
  if (it == object.end()) return Ok{};
  if (!it->is_string())
    return Error{memberPath(where, key) + ": expected a string, got " + typeName(*it)};
  *out = it->get<std::string>();
  return Ok{};
}

}  // namespace handshape
