// Landmark JSON (docs/file_formats.md, "Landmarks"). The shapes come from the
// trackers' own outputs: tfjs-models hand-pose-detection test data (arrays),
// MediaPipe Hands legacy JS results (multiHandWorldLandmarks, multiHandedness
// with {index, score, label}), the Python solution's protobuf fields as JSON
// (multi_hand_world_landmarks, {"landmark": [...]}, {"classification": [...]})
// and the Tasks HandLandmarker result (worldLandmarks, handedness as lists of
// {categoryName, score}).

#include "handshape/formats/landmarks.h"

#include "handshape/core/assert.h"
#include "handshape/core/file_io.h"
#include "handshape/formats/json_read.h"

#include "json_text.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <utility>

namespace handshape {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 3> kWorldKeys = {"multiHandWorldLandmarks",
                                                   "multi_hand_world_landmarks", "worldLandmarks"};
constexpr std::array<const char*, 3> kImageKeys = {"multiHandLandmarks", "multi_hand_landmarks",
                                                   "landmarks"};
constexpr std::array<const char*, 3> kHandednessKeys = {"multiHandedness", "multi_handedness",
                                                        "handedness"};
constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};

std::string frameWhere(int frame) { return "frame " + std::to_string(frame); }
std::string pointWhere(int frame, int landmark) {
  return frameWhere(frame) + ", landmark " + std::to_string(landmark) + " (" +
         std::string(kLandmarkNames[static_cast<std::size_t>(landmark)]) + ")";
}

template <std::size_t N>
const json* findAny(const json& object, const std::array<const char*, N>& keys,
                    const char** found_key = nullptr) {
  for (const char* key : keys) {
    const auto it = object.find(key);
    if (it != object.end()) {
      if (found_key != nullptr) *found_key = key;
      return &*it;
    }
  }
  return nullptr;
}

bool isResultObject(const json& v) {
  return v.is_object() && (findAny(v, kWorldKeys) != nullptr || findAny(v, kImageKeys) != nullptr);
}

// A point is [x, y, z] (first element a number) or {"x", ...}.
bool isPointLike(const json& v) {
  if (v.is_array()) return !v.empty() && (v[0].is_number() || detail::isNonFiniteMarker(v[0]));
  return v.is_object() && v.contains("x");
}

bool isEmptyFrame(const json& v) {
  return v.is_null() || ((v.is_array() || v.is_object()) && v.empty());
}

Status readCoordinate(const json& v, const std::string& where, const char* axis, double* out) {
  if (detail::isNonFiniteMarker(v))
    return Error{where + ": " + axis + " is not a finite number (" + v.get<std::string>() + ")"};
  if (!v.is_number()) return Error{where + ": " + axis + ": expected a number, got " + typeName(v)};
  const double d = v.get<double>();
  if (!std::isfinite(d)) return Error{where + ": " + axis + " is not a finite number"};
  *out = d;
  return Ok{};
}

Status readPoint(const json& v, int frame, int landmark, LandmarkFrame& out) {
  const auto l = static_cast<std::size_t>(landmark);
  out.present[l] = false;
  out.confidence[l] = 0;
  out.points[l] = Vec3::Zero();
  if (v.is_null()) return Ok{};  // a missing point
  const std::string where = pointWhere(frame, landmark);
  Vec3 p;
  if (v.is_array()) {
    if (v.size() != 3)
      return Error{where + ": expected 3 numbers [x, y, z], got " + std::to_string(v.size())};
    for (std::size_t k = 0; k < 3; ++k) {
      if (Status s = readCoordinate(v[k], where, kAxes[k], &p[static_cast<Eigen::Index>(k)]); !s)
        return s;
    }
  } else if (v.is_object()) {
    for (std::size_t k = 0; k < 3; ++k) {
      const auto it = v.find(kAxes[k]);
      if (it == v.end())
        return Error{where + ": missing \"" + kAxes[k] + "\" (expected {\"x\", \"y\", \"z\"})"};
      if (Status s = readCoordinate(*it, where, kAxes[k], &p[static_cast<Eigen::Index>(k)]); !s)
        return s;
    }
  } else {
    return Error{where + ": expected [x, y, z] or {\"x\", \"y\", \"z\"}, got " + typeName(v)};
  }
  out.points[l] = p;
  out.present[l] = true;
  out.confidence[l] = 1;
  return Ok{};
}

// One hand: a list of 21 points, or protobuf JSON {"landmark": [...]}.
Status readHand(const json& v, int frame, LandmarkFrame& out) {
  const json* list = &v;
  if (v.is_object()) {
    const auto it = v.find("landmark");
    if (it == v.end())
      return Error{frameWhere(frame) +
                   ": expected a list of 21 landmarks, got an object without \"landmark\""};
    list = &*it;
  }
  if (!list->is_array())
    return Error{frameWhere(frame) + ": expected a list of 21 landmarks, got " + typeName(*list)};
  if (list->size() != static_cast<std::size_t>(kLandmarkCount))
    return Error{frameWhere(frame) + ": expected 21 landmarks, got " +
                 std::to_string(list->size())};
  for (int i = 0; i < kLandmarkCount; ++i)
    if (Status s = readPoint((*list)[static_cast<std::size_t>(i)], frame, i, out); !s) return s;
  return Ok{};
}

std::optional<Side> sideFromLabel(std::string label) {
  std::transform(label.begin(), label.end(), label.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (label == "right") return Side::Right;
  if (label == "left") return Side::Left;
  return std::nullopt;
}

struct HandLabel {
  std::optional<Side> side;
  double score = 0;
};

// One handedness entry: {"label", "score"} (legacy), {"classification": [..]}
// (protobuf JSON), [{"categoryName", "score"}, ...] (Tasks). The first
// category is the top one.
Result<HandLabel> readHandLabel(const json& v, const std::string& where) {
  const json* entry = &v;
  if (entry->is_array()) {
    if (entry->empty()) return HandLabel{};
    entry = &(*entry)[0];
  }
  if (entry->is_object()) {
    if (const auto it = entry->find("classification"); it != entry->end()) {
      if (!it->is_array()) return Error{where + ".classification: expected a list"};
      if (it->empty()) return HandLabel{};
      entry = &(*it)[0];
    }
  }
  if (!entry->is_object())
    return Error{where + ": expected a handedness object, got " + typeName(*entry)};
  HandLabel out;
  for (const char* key : {"label", "categoryName", "category_name"}) {
    if (!entry->contains(key)) continue;
    std::string label;
    HANDSHAPE_TRY(readString(*entry, key, where, &label));
    out.side = sideFromLabel(label);
    if (!out.side)
      return Error{where + "." + key + ": expected \"Left\" or \"Right\", got \"" + label + "\""};
    break;
  }
  if (const auto it = entry->find("score"); it != entry->end()) {
    if (Status s = readCoordinate(*it, where, "score", &out.score); !s) return Error{s.error()};
  }
  return out;
}

// Resolved per sequence: which landmark set result objects are read from.
struct ResultState {
  std::optional<LandmarkSpace> space;  // World or Image once decided
};

Status readResult(const json& v, int frame, const LandmarkReadOptions& options, ResultState& state,
                  LandmarkFrame& out) {
  const char* world_key = nullptr;
  const char* image_key = nullptr;
  const json* world = findAny(v, kWorldKeys, &world_key);
  const json* image = findAny(v, kImageKeys, &image_key);
  if (!state.space) {
    LandmarkSpace s = options.space;
    if (s == LandmarkSpace::Auto)
      s = world != nullptr ? LandmarkSpace::World : LandmarkSpace::Image;
    state.space = s;
  }
  const bool use_world = *state.space == LandmarkSpace::World;
  const json* hands = use_world ? world : image;
  const char* key = use_world ? world_key : image_key;
  if (hands == nullptr)
    return Error{frameWhere(frame) + ": no " + (use_world ? "world" : "image") +
                 " landmarks in this result (expected " +
                 (use_world ? "multiHandWorldLandmarks or worldLandmarks"
                            : "multiHandLandmarks or landmarks") +
                 ")"};
  const std::string where = frameWhere(frame) + ", " + key;
  if (!hands->is_null() && !hands->is_array())
    return Error{where + ": expected a list of hands, got " + typeName(*hands)};

  std::vector<HandLabel> labels;
  const char* labels_key = nullptr;
  if (const json* h = findAny(v, kHandednessKeys, &labels_key); h != nullptr && !h->is_null()) {
    if (!h->is_array())
      return Error{frameWhere(frame) + ", " + labels_key + ": expected a list, got " +
                   typeName(*h)};
    for (std::size_t i = 0; i < h->size(); ++i) {
      Result<HandLabel> label = readHandLabel(
          (*h)[i], frameWhere(frame) + ", " + labels_key + "[" + std::to_string(i) + "]");
      if (!label) return Error{label.error()};
      labels.push_back(label.value());
    }
  }

  const std::size_t count = hands->is_null() ? 0 : hands->size();
  std::optional<std::size_t> chosen;
  if (options.hand_label) {
    for (std::size_t i = 0; i < count && i < labels.size(); ++i)
      if (labels[i].side == options.hand_label) {
        chosen = i;
        break;
      }
  } else if (static_cast<std::size_t>(options.hand_index) < count) {
    chosen = static_cast<std::size_t>(options.hand_index);
  }
  if (!chosen) return Ok{};  // no (such) hand in this frame: a missing frame
  if (Status s = readHand((*hands)[*chosen], frame, out); !s) return s;
  if (*chosen < labels.size()) {
    out.handedness = labels[*chosen].side;
    out.handedness_score = labels[*chosen].score;
  }
  return Ok{};
}

// Checked before a frame is allocated: a frame takes about 700 bytes, its
// JSON `null` 5.
std::string tooManyFrames(std::size_t n) {
  return std::to_string(n) + " frames, over the limit of " + std::to_string(kMaxLandmarkFrames);
}

Status checkUnits(LandmarkUnits file_units, const LandmarkReadOptions& options,
                  const std::string& what) {
  if (options.units && *options.units != file_units)
    return Error{"units: " + what + " are " + std::string(name(file_units)) +
                 ", not the requested " + std::string(name(*options.units))};
  return Ok{};
}

// The envelope's "arm" entry of one frame: null, or {"elbow", "shoulder",
// "other_shoulder"}, each null or [x, y, z] or [x, y, z, confidence].
Result<std::optional<ArmLandmarks>> readArm(const json& v, int frame) {
  if (v.is_null()) return std::optional<ArmLandmarks>{};
  const std::string where = "arm, " + frameWhere(frame);
  if (!v.is_object()) return Error{where + ": expected an object or null, got " + typeName(v)};
  if (Status s = rejectUnknown(v, where, {"elbow", "shoulder", "other_shoulder"}); !s)
    return Error{s.error()};
  ArmLandmarks arm;
  for (const auto& [key, point] : {std::pair<const char*, ArmPoint*>{"elbow", &arm.elbow},
                                   {"shoulder", &arm.shoulder},
                                   {"other_shoulder", &arm.other_shoulder}}) {
    const auto it = v.find(key);
    if (it == v.end() || it->is_null()) continue;
    const std::string at = where + ", " + key;
    if (!it->is_array() || (it->size() != 3 && it->size() != 4))
      return Error{at + ": expected [x, y, z] or [x, y, z, confidence]"};
    Vec3 p;
    for (std::size_t k = 0; k < 3; ++k)
      if (Status s = readCoordinate((*it)[k], at, kAxes[k], &p[static_cast<Eigen::Index>(k)]); !s)
        return Error{s.error()};
    double confidence = 1;
    if (it->size() == 4) {
      if (Status s = readCoordinate((*it)[3], at, "confidence", &confidence); !s)
        return Error{s.error()};
      if (confidence < 0 || confidence > 1)
        return Error{at + ": confidence must be in [0, 1], got " + describeJson((*it)[3])};
    }
    point->position = p;
    point->confidence = confidence;
  }
  if (!arm.any()) return std::optional<ArmLandmarks>{};
  return std::optional<ArmLandmarks>{arm};
}

json armJson(const std::optional<ArmLandmarks>& arm) {
  if (!arm || !arm->any()) return nullptr;
  json out = json::object();
  for (const auto& [key, point] : {std::pair<const char*, const ArmPoint*>{"elbow", &arm->elbow},
                                   {"shoulder", &arm->shoulder},
                                   {"other_shoulder", &arm->other_shoulder}}) {
    if (!point->present()) continue;
    json p = {point->position.x(), point->position.y(), point->position.z()};
    if (point->confidence != 1.0) p.push_back(point->confidence);
    out[key] = std::move(p);
  }
  return out;
}

Result<LandmarkSequence> readEnvelope(const json& v, const LandmarkReadOptions& options) {
  if (Status s = rejectUnknown(v, "",
                               {"format", "units", "fps", "handedness", "landmark_names", "frames",
                                "confidence", "arm"});
      !s)
    return Error{s.error()};
  const json& format = v["format"];
  if (!format.is_string() || format.get<std::string>() != kLandmarksFormat)
    return Error{"format: unsupported " + describeJson(format) + " (this version reads \"" +
                 std::string(kLandmarksFormat) + "\")"};
  LandmarkSequence seq;
  const auto units = v.find("units");
  if (units == v.end())
    return Error{"units: missing (one of world_m, image_px, image_normalized, model_mm)"};
  if (!units->is_string()) return Error{"units: expected a string, got " + typeName(*units)};
  const auto parsed_units = landmarkUnitsFromName(units->get<std::string>());
  if (!parsed_units)
    return Error{"units: unknown \"" + units->get<std::string>() +
                 "\" (one of world_m, image_px, image_normalized, model_mm)"};
  seq.units = *parsed_units;
  if (Status s = checkUnits(seq.units, options, "the file's landmarks"); !s)
    return Error{s.error()};
  if (const auto it = v.find("fps"); it != v.end()) {
    double fps = 0;
    if (Status s = readCoordinate(*it, "fps", "value", &fps); !s) return Error{s.error()};
    if (fps <= 0) return Error{"fps: must be positive, got " + describeJson(*it)};
    seq.fps = fps;
  }
  if (const auto it = v.find("handedness"); it != v.end()) {
    if (!it->is_string() || !sideFromLabel(it->get<std::string>()))
      return Error{"handedness: expected \"left\" or \"right\", got " + describeJson(*it)};
    seq.handedness = sideFromLabel(it->get<std::string>());
  }
  if (const auto it = v.find("landmark_names"); it != v.end()) {
    bool same = it->is_array() && it->size() == static_cast<std::size_t>(kLandmarkCount);
    for (std::size_t i = 0; same && i < it->size(); ++i)
      same = (*it)[i].is_string() && (*it)[i].get<std::string>() == kLandmarkNames[i];
    if (!same)
      return Error{
          "landmark_names: expected the 21 MediaPipe names in order (wrist, thumb_cmc, ...)"};
  }
  const auto frames = v.find("frames");
  if (frames == v.end()) return Error{"frames: missing"};
  if (!frames->is_array()) return Error{"frames: expected a list, got " + typeName(*frames)};
  if (frames->empty()) return Error{"frames: no frames (empty list)"};
  if (frames->size() > kMaxLandmarkFrames) return Error{"frames: " + tooManyFrames(frames->size())};
  seq.frames.resize(frames->size());
  for (std::size_t f = 0; f < frames->size(); ++f) {
    const json& frame = (*frames)[f];
    if (isEmptyFrame(frame)) continue;
    if (Status s = readHand(frame, static_cast<int>(f), seq.frames[f]); !s) return Error{s.error()};
  }
  if (const auto it = v.find("confidence"); it != v.end()) {
    if (!it->is_array() || it->size() != frames->size())
      return Error{"confidence: expected a list with one entry per frame (" +
                   std::to_string(frames->size()) + ")"};
    for (std::size_t f = 0; f < it->size(); ++f) {
      const json& c = (*it)[f];
      if (c.is_null()) continue;
      const std::string where = "confidence, " + frameWhere(static_cast<int>(f));
      if (!c.is_array() || c.size() != static_cast<std::size_t>(kLandmarkCount))
        return Error{where + ": expected 21 numbers or null"};
      for (std::size_t i = 0; i < c.size(); ++i) {
        LandmarkFrame& fr = seq.frames[f];
        if (c[i].is_null()) continue;
        double value = 0;
        if (Status s = readCoordinate(c[i], pointWhere(static_cast<int>(f), static_cast<int>(i)),
                                      "confidence", &value);
            !s)
          return Error{"confidence, " + s.error()};
        if (value < 0 || value > 1)
          return Error{"confidence, " + pointWhere(static_cast<int>(f), static_cast<int>(i)) +
                       ": expected a value in [0, 1], got " + describeJson(c[i])};
        if (fr.present[i]) fr.confidence[i] = value;
      }
    }
  }
  if (const auto it = v.find("arm"); it != v.end()) {
    if (!it->is_array() || it->size() != frames->size())
      return Error{"arm: expected a list with one entry per frame (" +
                   std::to_string(frames->size()) + ")"};
    for (std::size_t f = 0; f < it->size(); ++f) {
      Result<std::optional<ArmLandmarks>> arm = readArm((*it)[f], static_cast<int>(f));
      if (!arm) return Error{arm.error()};
      seq.frames[f].arm = arm.value();
    }
  }
  for (LandmarkFrame& fr : seq.frames)
    if (fr.handPresent()) fr.handedness = seq.handedness;
  return seq;
}

LandmarkUnits inferUnits(const LandmarkSequence& seq) {
  // World coordinates of a hand stay within a few decimetres of its centre;
  // pixel coordinates of any real image exceed 2 almost everywhere.
  for (const LandmarkFrame& f : seq.frames)
    for (std::size_t i = 0; i < f.points.size(); ++i)
      if (f.present[i] && (std::abs(f.points[i].x()) > 2 || std::abs(f.points[i].y()) > 2))
        return LandmarkUnits::ImagePixels;
  return LandmarkUnits::WorldMetres;
}

std::optional<Side> agreedHandedness(const std::vector<LandmarkFrame>& frames) {
  std::optional<Side> side;
  for (const LandmarkFrame& f : frames) {
    if (!f.handedness) continue;
    if (side && *side != *f.handedness) return std::nullopt;
    side = f.handedness;
  }
  return side;
}

enum class FrameKind { Unknown, Bare, Result };

Result<LandmarkSequence> readFrames(const json& list, bool single,
                                    const LandmarkReadOptions& options) {
  LandmarkSequence seq;
  ResultState state;
  FrameKind kind = FrameKind::Unknown;
  const std::size_t n = single ? 1 : list.size();
  if (n > kMaxLandmarkFrames) return Error{tooManyFrames(n)};
  seq.frames.resize(n);
  for (std::size_t f = 0; f < n; ++f) {
    const json& frame = single ? list : list[f];
    const int fi = static_cast<int>(f);
    if (isEmptyFrame(frame)) continue;  // no hand in this frame
    const FrameKind this_kind = isResultObject(frame) ? FrameKind::Result : FrameKind::Bare;
    if (kind != FrameKind::Unknown && this_kind != kind)
      return Error{frameWhere(fi) +
                   (this_kind == FrameKind::Result
                        ? ": a MediaPipe result object among bare landmark lists"
                        : ": a bare landmark list among MediaPipe result objects")};
    kind = this_kind;
    if (this_kind == FrameKind::Result) {
      if (Status s = readResult(frame, fi, options, state, seq.frames[f]); !s)
        return Error{s.error()};
    } else if (frame.is_array() || frame.is_object()) {
      if (Status s = readHand(frame, fi, seq.frames[f]); !s) return Error{s.error()};
    } else {
      return Error{frameWhere(fi) +
                   ": expected a list of 21 landmarks or a MediaPipe result object, got " +
                   typeName(frame)};
    }
  }
  if (kind == FrameKind::Result) {
    seq.units = *state.space == LandmarkSpace::World ? LandmarkUnits::WorldMetres
                                                     : LandmarkUnits::ImageNormalized;
    if (Status s = checkUnits(seq.units, options,
                              *state.space == LandmarkSpace::World
                                  ? "MediaPipe world landmarks"
                                  : "MediaPipe image landmarks (normalised to the image size)");
        !s)
      return Error{s.error()};
  } else {
    seq.units = options.units ? *options.units : inferUnits(seq);
  }
  seq.handedness = agreedHandedness(seq.frames);
  return seq;
}

}  // namespace

std::string_view name(LandmarkUnits units) {
  switch (units) {
    case LandmarkUnits::WorldMetres:
      return "world_m";
    case LandmarkUnits::ImagePixels:
      return "image_px";
    case LandmarkUnits::ImageNormalized:
      return "image_normalized";
    case LandmarkUnits::ModelMillimetres:
      return "model_mm";
  }
  HANDSHAPE_ASSERT(false, "unknown LandmarkUnits");
}

std::optional<LandmarkUnits> landmarkUnitsFromName(std::string_view text) {
  for (LandmarkUnits u : {LandmarkUnits::WorldMetres, LandmarkUnits::ImagePixels,
                          LandmarkUnits::ImageNormalized, LandmarkUnits::ModelMillimetres})
    if (name(u) == text) return u;
  return std::nullopt;
}

LandmarkFrame LandmarkFrame::full(const std::array<Vec3, kLandmarkCount>& points) {
  LandmarkFrame f;
  f.points = points;
  f.present.fill(true);
  f.confidence.fill(1.0);
  return f;
}

bool LandmarkFrame::handPresent() const {
  return std::any_of(present.begin(), present.end(), [](bool p) { return p; });
}

int LandmarkFrame::presentCount() const {
  return static_cast<int>(std::count(present.begin(), present.end(), true));
}

Result<LandmarkSequence> landmarksFromJson(const json& value, const LandmarkReadOptions& options) {
  HANDSHAPE_ASSERT(options.hand_index >= 0, "hand_index must be >= 0");
  if (value.is_object()) {
    if (value.contains("format")) return readEnvelope(value, options);
    if (isResultObject(value) || value.contains("landmark"))
      return readFrames(value, /*single=*/true, options);
    std::string keys;
    for (const auto& [key, _] : value.items()) keys += (keys.empty() ? "" : ", ") + key;
    return Error{
        "expected landmarks: an envelope with \"format\", a MediaPipe result "
        "(multiHandWorldLandmarks, multiHandLandmarks, worldLandmarks, landmarks) or "
        "{\"landmark\": [...]}; got an object with keys: " +
        (keys.empty() ? std::string("none") : keys)};
  }
  if (value.is_array()) {
    if (value.empty()) return Error{"no frames: the landmark list is empty"};
    // One frame if its first given element is a point; else a list of frames.
    const auto first =
        std::find_if(value.begin(), value.end(), [](const json& e) { return !e.is_null(); });
    const bool single = first != value.end() && isPointLike(*first);
    return readFrames(value, single, options);
  }
  return Error{"expected a JSON array or object of landmarks, got " + typeName(value)};
}

Result<LandmarkSequence> parseLandmarks(std::string_view text, const LandmarkReadOptions& options) {
  Result<json> value = detail::parseJsonText(text, /*mark_non_finite=*/true);
  if (!value) return Error{value.error()};
  return landmarksFromJson(value.value(), options);
}

Result<LandmarkSequence> readLandmarksFile(const std::string& path,
                                           const LandmarkReadOptions& options) {
  Result<std::string> text = readTextFile(path, kMaxLandmarkFileBytes, "a landmark file");
  if (!text) return Error{text.error()};
  Result<LandmarkSequence> seq = parseLandmarks(text.value(), options);
  if (!seq) return Error{(path == "-" ? std::string("<stdin>") : path) + ": " + seq.error()};
  return seq;
}

namespace {

json pointArray(const LandmarkFrame& f, std::size_t i) {
  if (!f.present[i]) return nullptr;
  const Vec3& p = f.points[i];
  HANDSHAPE_ASSERT(p.allFinite(), "landmark coordinates must be finite");
  return json::array({p.x(), p.y(), p.z()});
}

json pointObject(const LandmarkFrame& f, std::size_t i) {
  if (!f.present[i]) return nullptr;
  const Vec3& p = f.points[i];
  HANDSHAPE_ASSERT(p.allFinite(), "landmark coordinates must be finite");
  return json{{"x", p.x()}, {"y", p.y()}, {"z", p.z()}};
}

json frameArrays(const LandmarkFrame& f) {
  if (!f.handPresent()) return nullptr;
  json points = json::array();
  for (std::size_t i = 0; i < f.points.size(); ++i) points.push_back(pointArray(f, i));
  return points;
}

json mediaPipeFrame(const LandmarkFrame& f, std::optional<Side> fallback_side, const char* key) {
  json hands = json::array();
  json labels = json::array();
  if (f.handPresent()) {
    json points = json::array();
    for (std::size_t i = 0; i < f.points.size(); ++i) points.push_back(pointObject(f, i));
    hands.push_back(std::move(points));
    if (const std::optional<Side> side = f.handedness ? f.handedness : fallback_side) {
      // MediaPipe's handedness classes: index 0 = Left, 1 = Right.
      labels.push_back({{"index", *side == Side::Left ? 0 : 1},
                        {"score", f.handedness ? std::max(f.handedness_score, 0.0) : 1.0},
                        {"label", *side == Side::Left ? "Left" : "Right"}});
    }
  }
  json out{{key, std::move(hands)}};
  if (!labels.empty() || !f.handPresent()) out["multiHandedness"] = std::move(labels);
  return out;
}

}  // namespace

Result<json> landmarksToJson(const LandmarkSequence& seq, const LandmarkWriteOptions& options) {
  HANDSHAPE_ASSERT(!options.single_frame || seq.frames.size() == 1,
                   "single_frame needs exactly one frame");
  switch (options.shape) {
    case LandmarkShape::Arrays: {
      if (options.single_frame) return frameArrays(seq.frames[0]);
      json frames = json::array();
      for (const LandmarkFrame& f : seq.frames) frames.push_back(frameArrays(f));
      return frames;
    }
    case LandmarkShape::MediaPipe: {
      const char* key = nullptr;
      if (seq.units == LandmarkUnits::WorldMetres)
        key = "multiHandWorldLandmarks";
      else if (seq.units == LandmarkUnits::ImageNormalized)
        key = "multiHandLandmarks";
      else
        return Error{"MediaPipe results hold world metres or normalised image coordinates, not " +
                     std::string(name(seq.units)) + " (convert first, or use another shape)"};
      if (options.single_frame) return mediaPipeFrame(seq.frames[0], seq.handedness, key);
      json frames = json::array();
      for (const LandmarkFrame& f : seq.frames)
        frames.push_back(mediaPipeFrame(f, seq.handedness, key));
      return frames;
    }
    case LandmarkShape::Envelope: {
      json out{{"format", kLandmarksFormat}, {"units", name(seq.units)}};
      if (seq.fps) out["fps"] = *seq.fps;
      if (seq.handedness) out["handedness"] = name(*seq.handedness);
      out["landmark_names"] = kLandmarkNames;
      json frames = json::array();
      json confidence = json::array();
      bool any_confidence = false;
      for (const LandmarkFrame& f : seq.frames) {
        frames.push_back(frameArrays(f));
        json c = json::array();
        for (std::size_t i = 0; i < f.points.size(); ++i) {
          if (!f.present[i]) {
            c.push_back(nullptr);
            continue;
          }
          any_confidence = any_confidence || f.confidence[i] != 1.0;
          c.push_back(f.confidence[i]);
        }
        confidence.push_back(f.handPresent() ? std::move(c) : json(nullptr));
      }
      out["frames"] = std::move(frames);
      if (any_confidence) out["confidence"] = std::move(confidence);
      if (std::any_of(seq.frames.begin(), seq.frames.end(),
                      [](const LandmarkFrame& f) { return f.arm && f.arm->any(); })) {
        json arms = json::array();
        for (const LandmarkFrame& f : seq.frames) arms.push_back(armJson(f.arm));
        out["arm"] = std::move(arms);
      }
      return out;
    }
  }
  HANDSHAPE_ASSERT(false, "unknown LandmarkShape");
}

LandmarkFrame landmarkFrameFromPose(const HandPose& pose, Side side, LandmarkUnits units) {
  HANDSHAPE_ASSERT(isMetric(units), "the model's landmarks are metric");
  const double scale = units == LandmarkUnits::WorldMetres ? 1e-3 : 1.0;
  std::array<Vec3, kLandmarkCount> points;
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = pose.landmarks[i] * scale;
  LandmarkFrame f = LandmarkFrame::full(points);
  f.handedness = side;
  f.handedness_score = 1.0;
  return f;
}

LandmarkSequence convertUnits(const LandmarkSequence& seq, LandmarkUnits units) {
  HANDSHAPE_ASSERT(isMetric(seq.units) && isMetric(units),
                   "only metric landmark units convert (metres <-> millimetres)");
  LandmarkSequence out = seq;
  out.units = units;
  if (units == seq.units) return out;
  const double scale = units == LandmarkUnits::ModelMillimetres ? 1000.0 : 1e-3;
  for (LandmarkFrame& f : out.frames) {
    for (Vec3& p : f.points) p *= scale;
    if (f.arm)
      for (ArmPoint* a : {&f.arm->elbow, &f.arm->shoulder, &f.arm->other_shoulder})
        a->position *= scale;
  }
  return out;
}

}  // namespace handshape
