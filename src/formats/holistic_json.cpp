#include "handshape/formats/holistic_json.h"

#include "handshape/formats/json_read.h"
#include "handshape/formats/landmarks.h"

#include "json_text.h"  // detail::parseJsonText: Python writes NaN literals
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace handshape {
namespace {

using json = nlohmann::json;

// MediaPipe Pose's 33 landmarks in their documented order (the Pose
// landmarker's model card; pose-format's POSE_LANDMARKS uses the same names,
// which the .pose reader looks the arm up by: docs/file_formats.md).
constexpr std::array<const char*, kHolisticPosePoints> kPoseNames = {
    "NOSE",        "LEFT_EYE_INNER",  "LEFT_EYE",        "LEFT_EYE_OUTER", "RIGHT_EYE_INNER",
    "RIGHT_EYE",   "RIGHT_EYE_OUTER", "LEFT_EAR",        "RIGHT_EAR",      "MOUTH_LEFT",
    "MOUTH_RIGHT", "LEFT_SHOULDER",   "RIGHT_SHOULDER",  "LEFT_ELBOW",     "RIGHT_ELBOW",
    "LEFT_WRIST",  "RIGHT_WRIST",     "LEFT_PINKY",      "RIGHT_PINKY",    "LEFT_INDEX",
    "RIGHT_INDEX", "LEFT_THUMB",      "RIGHT_THUMB",     "LEFT_HIP",       "RIGHT_HIP",
    "LEFT_KNEE",   "RIGHT_KNEE",      "LEFT_ANKLE",      "RIGHT_ANKLE",    "LEFT_HEEL",
    "RIGHT_HEEL",  "LEFT_FOOT_INDEX", "RIGHT_FOOT_INDEX"};
// MediaPipe Hands' 21 landmarks (model/digits.h, Landmark).
constexpr std::array<const char*, kLandmarkCount> kHandNames = {"WRIST",
                                                                "THUMB_CMC",
                                                                "THUMB_MCP",
                                                                "THUMB_IP",
                                                                "THUMB_TIP",
                                                                "INDEX_FINGER_MCP",
                                                                "INDEX_FINGER_PIP",
                                                                "INDEX_FINGER_DIP",
                                                                "INDEX_FINGER_TIP",
                                                                "MIDDLE_FINGER_MCP",
                                                                "MIDDLE_FINGER_PIP",
                                                                "MIDDLE_FINGER_DIP",
                                                                "MIDDLE_FINGER_TIP",
                                                                "RING_FINGER_MCP",
                                                                "RING_FINGER_PIP",
                                                                "RING_FINGER_DIP",
                                                                "RING_FINGER_TIP",
                                                                "PINKY_MCP",
                                                                "PINKY_PIP",
                                                                "PINKY_DIP",
                                                                "PINKY_TIP"};

// The three components read, in the order their points are stored.
struct ComponentSpec {
  const char* component;  // the .pose component name
  const char* js;         // the JS solution's member
  const char* python;     // the Python solution's member
  std::size_t points;
  bool visibility;  // read "visibility" as the confidence
};
constexpr std::array<ComponentSpec, 3> kComponents = {{
    {"POSE_LANDMARKS", "poseLandmarks", "pose_landmarks", kHolisticPosePoints, true},
    {"LEFT_HAND_LANDMARKS", "leftHandLandmarks", "left_hand_landmarks", kLandmarkCount, false},
    {"RIGHT_HAND_LANDMARKS", "rightHandLandmarks", "right_hand_landmarks", kLandmarkCount, false},
}};
constexpr std::size_t kTotalPoints = kHolisticPosePoints + 2 * kLandmarkCount;

constexpr std::array<const char*, 11> kHolisticKeys = {
    "poseLandmarks",  "leftHandLandmarks",   "rightHandLandmarks",
    "faceLandmarks",  "poseWorldLandmarks",  "za",
    "pose_landmarks", "left_hand_landmarks", "right_hand_landmarks",
    "face_landmarks", "pose_world_landmarks"};

bool isHolisticFrame(const json& v) {
  if (!v.is_object()) return false;
  return std::any_of(kHolisticKeys.begin(), kHolisticKeys.end(),
                     [&](const char* k) { return v.contains(k); });
}

const json* firstFrame(const json& list) {
  for (const json& f : list)
    if (!f.is_null()) return &f;
  return nullptr;
}

// The member holding a component's list, if any: the JS name, else the
// Python name (both present is refused: which one is meant is unclear).
Result<const json*> member(const json& frame, const char* js, const char* python,
                           const std::string& where) {
  const bool has_js = frame.contains(js), has_py = frame.contains(python);
  if (has_js && has_py)
    return Error{where + ": both " + js + " and " + python + " given; expected one"};
  if (has_js) return &frame.at(js);
  if (has_py) return &frame.at(python);
  return static_cast<const json*>(nullptr);
}

// A list of landmarks in any accepted nesting, or nullptr when not detected.
Result<const json*> landmarkList(const json& value, const std::string& path) {
  const json* v = &value;
  if (v->is_object()) {  // protobuf JSON: {"landmark": [...]}
    if (!v->contains("landmark"))
      return Error{path +
                   ": expected a list of landmarks or {\"landmark\": [...]}, got an object "
                   "without \"landmark\""};
    v = &v->at("landmark");
  }
  if (v->is_null()) return static_cast<const json*>(nullptr);
  if (!v->is_array()) return Error{path + ": expected a list of landmarks, got " + typeName(*v)};
  if (v->empty()) return static_cast<const json*>(nullptr);
  // The Tasks HolisticLandmarker: a list per detected person; the first.
  if (v->front().is_array()) {
    const json& first = v->front();
    return first.empty() ? static_cast<const json*>(nullptr) : &first;
  }
  return v;
}

struct Point {
  float x = 0, y = 0, z = 0, confidence = 0;
};

Status readPoint(const json& p, const std::string& path, bool visibility, Point* out) {
  if (p.is_null()) {  // a missing point
    *out = Point{};
    return Ok{};
  }
  if (!p.is_object()) return Error{path + ": expected an {x, y, z} object, got " + typeName(p)};
  std::array<double, 3> xyz{};
  const std::array<const char*, 3> keys = {"x", "y", "z"};
  for (std::size_t d = 0; d < 3; ++d) {
    const std::string at = path + "." + keys[d];
    if (!p.contains(keys[d])) return Error{at + ": missing"};
    if (detail::isNonFiniteMarker(p.at(keys[d])))
      return Error{at + ": not a finite number (" + p.at(keys[d]).get<std::string>() + ")"};
    Result<double> v = readFiniteNumber(p.at(keys[d]), at);
    if (!v) return Error{v.error()};
    // A normalised coordinate beyond float range is not a MediaPipe output.
    if (std::abs(v.value()) > 1e6)
      return Error{at + ": " + describeJson(p.at(keys[d])) +
                   " is not a normalised image coordinate"};
    xyz[d] = v.value();
  }
  double conf = 1;
  if (visibility && p.contains("visibility")) {
    if (detail::isNonFiniteMarker(p.at("visibility")))
      return Error{path + ".visibility: not a finite number"};
    Result<double> v = readFiniteNumber(p.at("visibility"), path + ".visibility");
    if (!v) return Error{v.error()};
    conf = std::clamp(v.value(), 0.0, 1.0);
  }
  out->x = static_cast<float>(xyz[0]);
  out->y = static_cast<float>(xyz[1]);
  out->z = static_cast<float>(xyz[2]);
  out->confidence = static_cast<float>(conf);
  return Ok{};
}

// Reads `count` landmarks of `list` (or checks the length only, out = null).
Status readList(const json& list, const std::string& path, std::size_t count, bool visibility,
                Point* out) {
  if (list.size() != count)
    return Error{path + ": expected " + std::to_string(count) + " landmarks, got " +
                 std::to_string(list.size())};
  for (std::size_t i = 0; i < count; ++i) {
    Point p;
    HANDSHAPE_TRY(readPoint(list[i], path + "[" + std::to_string(i) + "]", visibility, &p));
    if (out != nullptr) out[i] = p;
  }
  return Ok{};
}

Result<double> readImageSide(const json& object, const char* key) {
  Result<double> v = readFiniteNumber(object.at(key), key);
  if (!v) return Error{v.error()};
  if (!(v.value() >= 1 && v.value() <= std::numeric_limits<std::uint16_t>::max() &&
        v.value() == std::floor(v.value())))
    return Error{std::string(key) + ": expected a whole number of pixels in [1, 65535], got " +
                 describeJson(object.at(key))};
  return v.value();
}

PoseHeader holisticHeader(std::uint16_t width, std::uint16_t height) {
  PoseHeader h;
  h.version = 0.1f;
  h.width = width;
  h.height = height;
  h.depth = 0;
  h.dims = 3;
  for (const ComponentSpec& spec : kComponents) {
    PoseComponent c;
    c.name = spec.component;
    c.format = "XYZC";
    if (spec.points == kHolisticPosePoints)
      c.points.assign(kPoseNames.begin(), kPoseNames.end());
    else
      c.points.assign(kHandNames.begin(), kHandNames.end());
    h.components.push_back(std::move(c));
  }
  return h;
}

}  // namespace

bool looksLikeHolisticJson(const json& value) {
  if (value.is_array()) {
    const json* f = firstFrame(value);
    return f != nullptr && isHolisticFrame(*f);
  }
  if (value.is_object() && value.contains("frames") && value.at("frames").is_array()) {
    const json* f = firstFrame(value.at("frames"));
    return f != nullptr && isHolisticFrame(*f);
  }
  return isHolisticFrame(value);
}

Result<HolisticFile> holisticFromJson(const json& value) {
  if (!looksLikeHolisticJson(value))
    return Error{
        "not MediaPipe Holistic results: expected an object with poseLandmarks, "
        "leftHandLandmarks or rightHandLandmarks, a list of them, or {\"frames\": [...]}"};
  // The envelope: {"frames": [...], "fps", "width", "height"}; a single
  // frame object may carry the image size too.
  const bool wrapped = value.is_object() && value.contains("frames");
  const json* frames = &value;
  json single;
  double fps = 0, width = 1, height = 1;
  bool image_size = false;
  if (value.is_object()) {
    if (wrapped) {
      HANDSHAPE_TRY(rejectUnknown(value, "", {"frames", "fps", "width", "height"}));
      frames = &value.at("frames");
    }
    if (value.contains("fps")) {
      Result<double> f = readFiniteNumber(value.at("fps"), "fps");
      if (!f) return Error{f.error()};
      if (!(f.value() >= 0))
        return Error{"fps: expected a number >= 0, got " + describeJson(value.at("fps"))};
      fps = f.value();
    }
    if (value.contains("width") != value.contains("height"))
      return Error{std::string(value.contains("width") ? "height" : "width") +
                   ": missing (the image size needs both width and height)"};
    if (value.contains("width")) {
      Result<double> w = readImageSide(value, "width");
      if (!w) return Error{w.error()};
      Result<double> h = readImageSide(value, "height");
      if (!h) return Error{h.error()};
      width = w.value();
      height = h.value();
      image_size = true;
    }
    if (!wrapped) {
      single = json::array({value});
      frames = &single;
    }
  }
  if (frames->size() > kMaxLandmarkFrames)
    return Error{"frames: " + std::to_string(frames->size()) + " frames, more than the limit of " +
                 std::to_string(kMaxLandmarkFrames)};

  HolisticFile out;
  out.image_size = image_size;
  PoseFile& pose = out.pose;
  pose.header =
      holisticHeader(static_cast<std::uint16_t>(width), static_cast<std::uint16_t>(height));
  pose.fps = fps;
  pose.frames = frames->size();
  pose.people = 1;
  pose.data.assign(pose.frames * kTotalPoints * 3, 0.0f);
  pose.confidence.assign(pose.frames * kTotalPoints, 0.0f);
  std::array<Point, kHolisticPosePoints> points{};
  for (std::size_t f = 0; f < pose.frames; ++f) {
    const json& frame = (*frames)[f];
    const std::string where = "frame " + std::to_string(f);
    if (frame.is_null()) continue;  // no person detected
    if (!frame.is_object())
      return Error{where + ": expected a Holistic results object, got " + typeName(frame)};
    for (const char* key : {"poseWorldLandmarks", "za", "pose_world_landmarks"}) {
      if (!frame.contains(key)) continue;
      const std::string path = where + ", " + key;
      Result<const json*> list = landmarkList(frame.at(key), path);
      if (!list) return Error{list.error()};
      if (list.value() != nullptr)  // checked, not used (holistic_json.h)
        HANDSHAPE_TRY(readList(*list.value(), path, kHolisticPosePoints, true, nullptr));
    }
    std::size_t offset = 0;
    for (const ComponentSpec& spec : kComponents) {
      Result<const json*> m = member(frame, spec.js, spec.python, where);
      if (!m) return Error{m.error()};
      const std::size_t first = offset;
      offset += spec.points;
      if (m.value() == nullptr) continue;
      const std::string path = where + ", " + (frame.contains(spec.js) ? spec.js : spec.python);
      Result<const json*> list = landmarkList(*m.value(), path);
      if (!list) return Error{list.error()};
      if (list.value() == nullptr) continue;  // not detected in this frame
      HANDSHAPE_TRY(readList(*list.value(), path, spec.points, spec.visibility, points.data()));
      for (std::size_t i = 0; i < spec.points; ++i) {
        const std::size_t point = f * kTotalPoints + first + i;
        // As pose-format's holistic.py stores them: pixels in x and y, z
        // unscaled (pose_format.h, poseHandLandmarks).
        pose.data[point * 3 + 0] = points[i].x * static_cast<float>(width);
        pose.data[point * 3 + 1] = points[i].y * static_cast<float>(height);
        pose.data[point * 3 + 2] = points[i].z;
        pose.confidence[point] = points[i].confidence;
      }
    }
  }
  return out;
}

Result<HolisticFile> parseHolisticJson(std::string_view text) {
  Result<json> value = detail::parseJsonText(text, /*mark_non_finite=*/true);
  if (!value) return Error{value.error()};
  return holisticFromJson(value.value());
}

std::optional<Result<HolisticFile>> parseIfHolisticJson(std::string_view text) {
  Result<json> value = detail::parseJsonText(text, /*mark_non_finite=*/true);
  if (!value || !looksLikeHolisticJson(value.value())) return std::nullopt;
  return holisticFromJson(value.value());
}

Result<HolisticFile> readHolisticJsonFile(const std::string& path) {
  Result<std::string> text = readTextFile(path, kMaxHolisticFileBytes, "a Holistic JSON file");
  if (!text) return Error{text.error()};
  Result<HolisticFile> file = parseHolisticJson(text.value());
  if (!file) return Error{(path == "-" ? std::string("<stdin>") : path) + ": " + file.error()};
  return file;
}

Result<json> holisticJsonFromPose(const PoseFile& file, std::size_t first, std::size_t count) {
  if (first > file.frames || count > file.frames - first)
    return Error{"frames " + std::to_string(first) + " to " + std::to_string(first + count) +
                 " asked for, the file has " + std::to_string(file.frames)};
  if (file.header.width == 0 || file.header.height == 0) return Error{"the file has no image size"};
  // Per component and Holistic point, the file's point index (a `.pose`
  // file may keep a subset of the body's points, by name: the shared
  // recordings keep 8 of 33); nullopt: not in the file, written as not seen.
  std::array<std::vector<std::optional<std::size_t>>, kComponents.size()> index;
  if (file.header.dims < 3) return Error{"the file's points have no z"};
  for (std::size_t c = 0; c < kComponents.size(); ++c) {
    const ComponentSpec& spec = kComponents[c];
    const PoseComponent* component = file.header.component(spec.component);
    if (component == nullptr) return Error{std::string("no ") + spec.component + " component"};
    const std::size_t offset = *file.header.componentOffset(spec.component);
    index[c].assign(spec.points, std::nullopt);
    if (spec.points == kLandmarkCount) {
      if (component->points.size() != kLandmarkCount)
        return Error{std::string(spec.component) + ": " + std::to_string(component->points.size()) +
                     " points, expected 21"};
      for (std::size_t i = 0; i < kLandmarkCount; ++i) index[c][i] = offset + i;
      continue;
    }
    for (std::size_t j = 0; j < component->points.size(); ++j)
      for (std::size_t i = 0; i < kHolisticPosePoints; ++i)
        if (component->points[j] == kPoseNames[i]) index[c][i] = offset + j;
  }
  const double w = file.header.width, h = file.header.height;
  json frames = json::array();
  for (std::size_t f = first; f < first + count; ++f) {
    json frame = json::object();
    for (std::size_t c = 0; c < kComponents.size(); ++c) {
      const ComponentSpec& spec = kComponents[c];
      json list = json::array();
      bool any = false;
      for (std::size_t i = 0; i < spec.points; ++i) {
        json p = {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}};
        double conf = 0;
        if (const std::optional<std::size_t> point = index[c][i]) {
          conf = static_cast<double>(file.pointConfidence(f, 0, *point));
          p = {{"x", static_cast<double>(file.coordinate(f, 0, *point, 0)) / w},
               {"y", static_cast<double>(file.coordinate(f, 0, *point, 1)) / h},
               {"z", static_cast<double>(file.coordinate(f, 0, *point, 2))}};
        }
        if (spec.visibility) {
          p["visibility"] = conf;
        } else if (!(conf > 0)) {
          p = nullptr;  // a hand point not detected: read back as missing
        }
        if (conf > 0) any = true;
        list.push_back(std::move(p));
      }
      if (any) frame[spec.js] = std::move(list);  // absent: not detected
    }
    frames.push_back(std::move(frame));
  }
  json out = json::object();
  out["fps"] = file.fps;
  out["width"] = file.header.width;
  out["height"] = file.header.height;
  out["frames"] = std::move(frames);
  return out;
}

}  // namespace handshape
