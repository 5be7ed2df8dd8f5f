#include "handshape/formats/handshape_json.h"

#include "handshape/formats/json_read.h"

#include "json_text.h"
#include <cmath>
#include <string>

namespace handshape {
namespace {

using nlohmann::json;

// A direction: a name ("down-forward") or [x, y, z] in the signer's space.
Status readDirection(const json& obj, const char* key, Vec3* out) {
  const auto it = obj.find(key);
  if (it == obj.end()) return Ok{};
  const std::string path = std::string("orientation.") + key;
  if (it->is_string()) {
    Result<Vec3> d = parseDirection(it->get<std::string>());
    if (!d) return Error{path + ": " + d.error()};
    *out = d.value();
    return Ok{};
  }
  if (it->is_array() && it->size() == 3) {
    for (std::size_t i = 0; i < 3; ++i) {
      const json& c = (*it)[i];
      if (!c.is_number() || !std::isfinite(c.get<double>()))
        return Error{path + "[" + std::to_string(i) + "]: expected a finite number"};
      (*out)[static_cast<Eigen::Index>(i)] = c.get<double>();
    }
    return Ok{};
  }
  return Error{path + ": expected a direction name (up, down, left, right, forward, back) or " +
               "[x, y, z], got " + typeName(*it)};
}

Result<HandOrientation> orientationFromJson(const json& v) {
  if (!v.is_object()) return Error{"orientation: expected an object, got " + typeName(v)};
  HANDSHAPE_TRY(
      rejectUnknown(v, "orientation",
                    {"fingers", "palm", "wrist_flexion", "wrist_deviation", "forearm_rotation"}));
  HandOrientation o;
  HANDSHAPE_TRY(readDirection(v, "fingers", &o.fingers));
  HANDSHAPE_TRY(readDirection(v, "palm", &o.palm));
  HANDSHAPE_TRY(readNumber(v, "wrist_flexion", "orientation", &o.wrist.flexion));
  HANDSHAPE_TRY(readNumber(v, "wrist_deviation", "orientation", &o.wrist.deviation));
  HANDSHAPE_TRY(readNumber(v, "forearm_rotation", "orientation", &o.wrist.forearm_rotation));
  return makeOrientation(o.fingers, o.palm, o.wrist);
}

}  // namespace

json toJson(const HandOrientation& o) {
  auto direction = [](const Vec3& d) -> json {
    // A named direction when it is one exactly, else the vector.
    const std::string n = directionName(d);
    Result<Vec3> named = parseDirection(n);
    if (named && (named.value() - d).norm() < 1e-9) return n;
    return json::array({d.x(), d.y(), d.z()});
  };
  return {{"fingers", direction(o.fingers)},
          {"palm", direction(o.palm)},
          {"wrist_flexion", o.wrist.flexion},
          {"wrist_deviation", o.wrist.deviation},
          {"forearm_rotation", o.wrist.forearm_rotation}};
}

Result<HandOrientation> parseOrientationJson(const json& value) {
  return orientationFromJson(value);
}

Result<Handshape> handshapeFromJson(const json& value) {
  if (!value.is_object()) return Error{"handshape: expected a JSON object, got " + typeName(value)};
  HANDSHAPE_TRY(rejectUnknown(
      value, "",
      {"format", "name", "hand", "thumb", "index", "middle", "ring", "pinky", "orientation"}));
  Handshape h;
  if (const auto it = value.find("format"); it != value.end()) {
    if (!it->is_string()) return Error{"format: expected a string, got " + typeName(*it)};
    if (it->get<std::string>() != kHandshapeFormat)
      return Error{"format: unsupported \"" + it->get<std::string>() + "\" (this version reads \"" +
                   std::string(kHandshapeFormat) + "\")"};
  }
  if (const auto it = value.find("name"); it != value.end()) {
    if (!it->is_string()) return Error{"name: expected a string, got " + typeName(*it)};
    h.name = it->get<std::string>();
  }
  if (const auto it = value.find("hand"); it != value.end()) {
    if (!it->is_string())
      return Error{"hand: expected \"right\" or \"left\", got " + typeName(*it)};
    const std::string s = it->get<std::string>();
    if (s == "right")
      h.side = Side::Right;
    else if (s == "left")
      h.side = Side::Left;
    else
      return Error{"hand: expected \"right\" or \"left\", got \"" + s + "\""};
  }
  if (const auto it = value.find("thumb"); it != value.end()) {
    if (!it->is_object()) return Error{"thumb: expected an object, got " + typeName(*it)};
    HANDSHAPE_TRY(rejectUnknown(*it, "thumb", {"spread", "bend", "mcp", "ip"}));
    ThumbControls& t = h.controls.thumb;
    HANDSHAPE_TRY(readNumber(*it, "spread", "thumb", &t.spread));
    HANDSHAPE_TRY(readNumber(*it, "bend", "thumb", &t.bend));
    HANDSHAPE_TRY(readNumber(*it, "mcp", "thumb", &t.mcp));
    HANDSHAPE_TRY(readNumber(*it, "ip", "thumb", &t.ip));
  }
  for (Finger f : kFingers) {
    const std::string key(name(f));
    const auto it = value.find(key);
    if (it == value.end()) continue;
    if (!it->is_object()) return Error{key + ": expected an object, got " + typeName(*it)};
    HANDSHAPE_TRY(rejectUnknown(*it, key, {"spread", "bend", "hook"}));
    FingerControls& c = h.controls.finger(f);
    HANDSHAPE_TRY(readNumber(*it, "spread", key, &c.spread));
    HANDSHAPE_TRY(readNumber(*it, "bend", key, &c.bend));
    HANDSHAPE_TRY(readNumber(*it, "hook", key, &c.hook));
  }
  if (const auto it = value.find("orientation"); it != value.end()) {
    Result<HandOrientation> o = orientationFromJson(*it);
    if (!o) return Error{o.error()};
    h.orientation = o.value();
  }
  return h;
}

Result<Handshape> parseHandshape(std::string_view text) {
  Result<json> value = detail::parseJsonText(text);
  if (!value) return Error{value.error()};
  return handshapeFromJson(value.value());
}

json toJson(const Handshape& h) {
  json j;
  j["format"] = kHandshapeFormat;
  if (!h.name.empty()) j["name"] = h.name;
  j["hand"] = name(h.side);
  const ThumbControls& t = h.controls.thumb;
  j["thumb"] = {{"spread", t.spread}, {"bend", t.bend}, {"mcp", t.mcp}, {"ip", t.ip}};
  for (Finger f : kFingers) {
    const FingerControls& c = h.controls.finger(f);
    j[std::string(name(f))] = {{"spread", c.spread}, {"bend", c.bend}, {"hook", c.hook}};
  }
  if (h.orientation) j["orientation"] = toJson(*h.orientation);
  return j;
}

}  // namespace handshape
