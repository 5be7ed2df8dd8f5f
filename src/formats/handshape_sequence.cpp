#include "handshape/formats/handshape_sequence.h"

#include "handshape/core/assert.h"
#include "handshape/formats/json_read.h"

#include "json_text.h"
#include <algorithm>
#include <cmath>

namespace handshape {
namespace {

using detail::typeName;
using nlohmann::json;

// Grid samples this close to a key time are dropped in favour of the key:
// two samples 1 ms apart add nothing at animation frame rates (≤ 120 fps).
constexpr double kMergeSeconds = 1e-3;

std::string keyWhere(std::size_t i) { return "keys[" + std::to_string(i) + "]"; }

std::optional<Interpolation> interpolationFromName(std::string_view text) {
  for (Interpolation i :
       {Interpolation::Linear, Interpolation::Smooth, Interpolation::Step, Interpolation::Monotone})
    if (name(i) == text) return i;
  return std::nullopt;
}

Result<SequenceKey> readKey(const json& v, std::size_t i, Side side,
                            const HandshapeResolver& resolver) {
  const std::string where = keyWhere(i);
  if (!v.is_object()) return Error{where + ": expected an object, got " + typeName(v)};
  if (Status s = rejectUnknown(v, where, {"time", "handshape", "position"}); !s)
    return Error{s.error()};
  SequenceKey key;
  if (const auto p = v.find("position"); p != v.end()) {
    const std::string at = where + ".position";
    if (!p->is_array() || p->size() != 3)
      return Error{at + ": expected [x, y, z] (mm, the signer's space), got " + describeJson(*p)};
    Vec3 position;
    for (std::size_t k = 0; k < 3; ++k) {
      const json& c = (*p)[k];
      if (!c.is_number())
        return Error{at + "[" + std::to_string(k) + "]: expected a number (mm), got " +
                     typeName(c)};
      position[static_cast<Eigen::Index>(k)] = c.get<double>();
      if (!std::isfinite(position[static_cast<Eigen::Index>(k)]) ||
          std::abs(position[static_cast<Eigen::Index>(k)]) > kMaxPositionMm)
        return Error{at + "[" + std::to_string(k) + "]: " + describeJson(c) +
                     " is not a finite number within " +
                     std::to_string(static_cast<int>(kMaxPositionMm)) + " mm"};
    }
    key.position = position;
  }
  const auto time = v.find("time");
  if (time == v.end()) return Error{where + ".time: missing (seconds)"};
  if (!time->is_number())
    return Error{where + ".time: expected a number (seconds), got " + typeName(*time)};
  key.time = time->get<double>();
  if (!std::isfinite(key.time)) return Error{where + ".time: not a finite number"};
  if (key.time < 0) return Error{where + ".time: must be >= 0, got " + describeJson(*time)};
  if (key.time > kMaxSequenceSeconds)
    return Error{where + ".time: " + describeJson(*time) + " s is beyond the limit of " +
                 std::to_string(static_cast<int>(kMaxSequenceSeconds)) + " s"};

  const auto shape = v.find("handshape");
  if (shape == v.end())
    return Error{where + ".handshape: missing (a handshape/1 object or a name)"};
  if (shape->is_string()) {
    key.reference = shape->get<std::string>();
    if (key.reference.empty()) return Error{where + ".handshape: empty name"};
    if (!resolver)
      return Error{where + ".handshape: \"" + key.reference +
                   "\" is a name, but no handshape library is connected to resolve it"};
    Result<Handshape> resolved = resolver(key.reference);
    if (!resolved)
      return Error{where + ".handshape: \"" + key.reference + "\": " + resolved.error()};
    // A library handshape is a shape for either hand; the sequence says
    // which, and a left hand takes the mirror of its orientation (H's
    // fingers point the other way), as --hand does (handshapeForSide).
    key.handshape = handshapeForSide(resolved.value(), side);
    return key;
  }
  if (!shape->is_object())
    return Error{where + ".handshape: expected a handshape/1 object or a name, got " +
                 typeName(*shape)};
  Result<Handshape> inline_shape = handshapeFromJson(*shape);
  if (!inline_shape) return Error{where + ".handshape." + inline_shape.error()};
  if (shape->contains("hand") && inline_shape.value().side != side)
    return Error{where + ".handshape.hand: \"" + std::string(name(inline_shape.value().side)) +
                 "\" differs from the sequence's hand \"" + std::string(name(side)) + "\""};
  key.handshape = inline_shape.value();
  key.handshape.side = side;
  return key;
}

double smoothstep(double u) { return u * u * (3.0 - 2.0 * u); }

// The PCHIP tangent (Fritsch & Butland's weighted harmonic mean, as in
// Fritsch & Carlson 1980) at a key between secants d0 (over h0 seconds) and
// d1 (over h1): zero where the secants differ in sign or one is zero, which
// keeps every segment monotone.
double monotoneTangent(double d0, double h0, double d1, double h1) {
  if (d0 * d1 <= 0) return 0.0;
  const double w0 = 2.0 * h1 + h0;
  const double w1 = h1 + 2.0 * h0;
  return (w0 + w1) / (w0 / d0 + w1 / d1);
}

HandshapeControls clampedControls(const HandModel& model, const HandshapeControls& c) {
  HandshapeControls out = c;
  for (int i = 0; i < kControlCount; ++i) {
    const auto id = static_cast<Control>(i);
    set(out, id, controlRange(model.limits(), id).clamp(get(c, id)));
  }
  return out;
}

}  // namespace

std::string_view name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::Linear:
      return "linear";
    case Interpolation::Smooth:
      return "smooth";
    case Interpolation::Step:
      return "step";
    case Interpolation::Monotone:
      return "monotone";
  }
  HANDSHAPE_ASSERT(false, "unknown Interpolation");
}

Handshape handshapeForSide(const Handshape& handshape, Side side) {
  Handshape out = handshape;
  if (side != handshape.side && out.orientation)
    out.orientation = mirroredOrientation(*out.orientation);
  out.side = side;
  return out;
}

HandshapeSequence sequenceForSide(const HandshapeSequence& sequence, Side side) {
  HandshapeSequence out = sequence;
  // Keys carry the sequence's side (readKey), so the sequence's decides.
  for (SequenceKey& k : out.keys) {
    k.handshape.side = sequence.side;
    k.handshape = handshapeForSide(k.handshape, side);
    if (k.position && side != sequence.side) k.position->x() = -k.position->x();
  }
  out.side = side;
  return out;
}

Result<HandshapeSequence> handshapeSequenceFromJson(const json& value,
                                                    const HandshapeResolver& resolver) {
  if (!value.is_object())
    return Error{"handshape sequence: expected a JSON object, got " + typeName(value)};
  if (Status s = rejectUnknown(value, "", {"format", "name", "hand", "interpolation", "keys"}); !s)
    return Error{s.error()};
  const auto format = value.find("format");
  if (format == value.end())
    return Error{"format: missing (expected \"" + std::string(kHandshapeSequenceFormat) + "\")"};
  if (!format->is_string() || format->get<std::string>() != kHandshapeSequenceFormat)
    return Error{"format: unsupported " + describeJson(*format) + " (this version reads \"" +
                 std::string(kHandshapeSequenceFormat) + "\")"};
  HandshapeSequence seq;
  if (const auto it = value.find("name"); it != value.end()) {
    if (!it->is_string()) return Error{"name: expected a string, got " + typeName(*it)};
    seq.name = it->get<std::string>();
  }
  if (const auto it = value.find("hand"); it != value.end()) {
    const std::string s = it->is_string() ? it->get<std::string>() : "";
    if (s != "right" && s != "left")
      return Error{"hand: expected \"right\" or \"left\", got " + describeJson(*it)};
    seq.side = s == "right" ? Side::Right : Side::Left;
  }
  if (const auto it = value.find("interpolation"); it != value.end()) {
    const auto i = it->is_string() ? interpolationFromName(it->get<std::string>()) : std::nullopt;
    if (!i)
      return Error{
          "interpolation: expected \"linear\", \"smooth\", \"step\" or \"monotone\", got " +
          describeJson(*it)};
    seq.interpolation = *i;
  }
  const auto keys = value.find("keys");
  if (keys == value.end()) return Error{"keys: missing (a list of {time, handshape})"};
  if (!keys->is_array()) return Error{"keys: expected a list, got " + typeName(*keys)};
  if (keys->empty()) return Error{"keys: no keys (empty list)"};
  if (keys->size() > kMaxSequenceKeys)
    return Error{"keys: " + std::to_string(keys->size()) + " keys, over the limit of " +
                 std::to_string(kMaxSequenceKeys)};
  for (std::size_t i = 0; i < keys->size(); ++i) {
    Result<SequenceKey> key = readKey((*keys)[i], i, seq.side, resolver);
    if (!key) return Error{key.error()};
    if (!seq.keys.empty() && key.value().time <= seq.keys.back().time)
      return Error{keyWhere(i) + ".time: " + std::to_string(key.value().time) +
                   " s is not after the previous key's " + std::to_string(seq.keys.back().time) +
                   " s (times must increase strictly)"};
    seq.keys.push_back(std::move(key).value());
  }
  return seq;
}

Result<HandshapeSequence> parseHandshapeSequence(std::string_view text,
                                                 const HandshapeResolver& resolver) {
  Result<json> value = detail::parseJsonText(text);
  if (!value) return Error{value.error()};
  return handshapeSequenceFromJson(value.value(), resolver);
}

json toJson(const HandshapeSequence& seq) {
  json out{{"format", kHandshapeSequenceFormat}};
  if (!seq.name.empty()) out["name"] = seq.name;
  out["hand"] = name(seq.side);
  out["interpolation"] = name(seq.interpolation);
  json keys = json::array();
  for (const SequenceKey& k : seq.keys) {
    json shape;
    if (!k.reference.empty()) {
      shape = k.reference;
    } else {
      shape = toJson(k.handshape);
      shape.erase("hand");  // the sequence's hand governs
    }
    json key{{"time", k.time}, {"handshape", std::move(shape)}};
    if (k.position) key["position"] = {k.position->x(), k.position->y(), k.position->z()};
    keys.push_back(std::move(key));
  }
  out["keys"] = std::move(keys);
  return out;
}

HandshapeControls sampleControls(const HandModel& model, const HandshapeSequence& seq,
                                 double time) {
  HANDSHAPE_ASSERT(!seq.keys.empty(), "a sequence has at least one key");
  HANDSHAPE_ASSERT(std::isfinite(time), "sample time must be finite");
  const auto& keys = seq.keys;
  if (time <= keys.front().time) return clampedControls(model, keys.front().handshape.controls);
  if (time >= keys.back().time) return clampedControls(model, keys.back().handshape.controls);
  // First key strictly after `time`; the segment is [next - 1, next].
  const auto next = std::upper_bound(keys.begin(), keys.end(), time,
                                     [](double t, const SequenceKey& k) { return t < k.time; });
  const SequenceKey& k1 = *next;
  const SequenceKey& k0 = *(next - 1);
  const HandshapeControls a = clampedControls(model, k0.handshape.controls);
  if (seq.interpolation == Interpolation::Step) return a;
  const HandshapeControls b = clampedControls(model, k1.handshape.controls);
  double u = (time - k0.time) / (k1.time - k0.time);
  if (seq.interpolation == Interpolation::Monotone) {
    const bool has_prev = next - 1 != keys.begin();
    const bool has_next = next + 1 != keys.end();
    const double h = k1.time - k0.time;
    HandshapeControls before, after;
    if (has_prev) before = clampedControls(model, (next - 2)->handshape.controls);
    if (has_next) after = clampedControls(model, (next + 1)->handshape.controls);
    const double h_prev = has_prev ? k0.time - (next - 2)->time : 0.0;
    const double h_next = has_next ? (next + 1)->time - k1.time : 0.0;
    // Hermite basis on u in [0, 1]; tangents are per second, so scaled by h.
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    HandshapeControls out;
    for (int i = 0; i < kControlCount; ++i) {
      const auto id = static_cast<Control>(i);
      const double y0 = get(a, id), y1 = get(b, id);
      const double d = (y1 - y0) / h;
      const double m0 =
          has_prev ? monotoneTangent((y0 - get(before, id)) / h_prev, h_prev, d, h) : 0.0;
      const double m1 =
          has_next ? monotoneTangent(d, h, (get(after, id) - y1) / h_next, h_next) : 0.0;
      set(out, id, h00 * y0 + h10 * h * m0 + h01 * y1 + h11 * h * m1);
    }
    return out;
  }
  if (seq.interpolation == Interpolation::Smooth) u = smoothstep(u);
  HandshapeControls out;
  for (int i = 0; i < kControlCount; ++i) {
    const auto id = static_cast<Control>(i);
    set(out, id, (1.0 - u) * get(a, id) + u * get(b, id));
  }
  return out;
}

HandOrientation sampleOrientation(const HandshapeSequence& seq, double time) {
  HANDSHAPE_ASSERT(!seq.keys.empty(), "a sequence has at least one key");
  HANDSHAPE_ASSERT(std::isfinite(time), "sample time must be finite");
  const auto& keys = seq.keys;
  auto of = [](const SequenceKey& k) {
    return k.handshape.orientation.value_or(HandOrientation{});
  };
  if (time <= keys.front().time) return of(keys.front());
  if (time >= keys.back().time) return of(keys.back());
  const auto next = std::upper_bound(keys.begin(), keys.end(), time,
                                     [](double t, const SequenceKey& k) { return t < k.time; });
  const HandOrientation a = of(*(next - 1)), b = of(*next);
  if (seq.interpolation == Interpolation::Step || a == b) return a;
  double u = (time - (next - 1)->time) / (next->time - (next - 1)->time);
  if (seq.interpolation != Interpolation::Linear) u = smoothstep(u);
  const Quat q = Quat(a.signerFromPalm()).slerp(u, Quat(b.signerFromPalm()));
  const Mat3 r = q.toRotationMatrix();
  HandOrientation out;
  out.fingers = r.col(2);
  out.palm = r.col(0);
  out.wrist = {(1 - u) * a.wrist.flexion + u * b.wrist.flexion,
               (1 - u) * a.wrist.deviation + u * b.wrist.deviation,
               (1 - u) * a.wrist.forearm_rotation + u * b.wrist.forearm_rotation};
  return out;
}

bool HandshapeSequence::hasTrajectory() const {
  return std::any_of(keys.begin(), keys.end(),
                     [](const SequenceKey& k) { return k.position.has_value(); });
}

Vec3 samplePosition(const HandshapeSequence& seq, double time) {
  HANDSHAPE_ASSERT(!seq.keys.empty(), "a sequence has at least one key");
  HANDSHAPE_ASSERT(std::isfinite(time), "sample time must be finite");
  const auto& keys = seq.keys;
  auto of = [](const SequenceKey& k) { return k.position.value_or(Vec3::Zero()); };
  if (time <= keys.front().time) return of(keys.front());
  if (time >= keys.back().time) return of(keys.back());
  const auto next = std::upper_bound(keys.begin(), keys.end(), time,
                                     [](double t, const SequenceKey& k) { return t < k.time; });
  const SequenceKey& k0 = *(next - 1);
  const SequenceKey& k1 = *next;
  const Vec3 a = of(k0), b = of(k1);
  if (seq.interpolation == Interpolation::Step) return a;
  double u = (time - k0.time) / (k1.time - k0.time);
  if (seq.interpolation == Interpolation::Monotone) {
    // As sampleControls: per coordinate, PCHIP tangents, Hermite basis.
    const bool has_prev = next - 1 != keys.begin();
    const bool has_next = next + 1 != keys.end();
    const double h = k1.time - k0.time;
    const double h_prev = has_prev ? k0.time - (next - 2)->time : 0.0;
    const double h_next = has_next ? (next + 1)->time - k1.time : 0.0;
    const Vec3 before = has_prev ? of(*(next - 2)) : a;
    const Vec3 after = has_next ? of(*(next + 1)) : b;
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u;
    const double h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    Vec3 out;
    for (Eigen::Index i = 0; i < 3; ++i) {
      const double d = (b[i] - a[i]) / h;
      const double m0 = has_prev ? monotoneTangent((a[i] - before[i]) / h_prev, h_prev, d, h) : 0.0;
      const double m1 = has_next ? monotoneTangent(d, h, (after[i] - b[i]) / h_next, h_next) : 0.0;
      out[i] = h00 * a[i] + h10 * h * m0 + h01 * b[i] + h11 * h * m1;
    }
    return out;
  }
  if (seq.interpolation == Interpolation::Smooth) u = smoothstep(u);
  return (1.0 - u) * a + u * b;
}

Status checkAnimationSize(const HandshapeSequence& seq, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) return Error{"fps: must be a positive number"};
  if (fps > kMaxAnimationFps)
    return Error{"fps: " + std::to_string(fps) + " is over the limit of " +
                 std::to_string(static_cast<int>(kMaxAnimationFps))};
  // Both counts are bounded by the parser's limits, so no overflow here.
  const double grid = std::floor(seq.duration() * fps) + 1;
  const double samples = grid + static_cast<double>(seq.keys.size());
  if (samples > static_cast<double>(kMaxAnimationFrames))
    return Error{"the animation: " + std::to_string(seq.duration()) + " s at " +
                 std::to_string(fps) + " fps with " + std::to_string(seq.keys.size()) +
                 " keys is " + std::to_string(static_cast<std::size_t>(samples)) +
                 " samples, over the limit of " + std::to_string(kMaxAnimationFrames) +
                 " (lower --fps)"};
  return Ok{};
}

std::vector<double> animationTimes(const HandshapeSequence& seq, double fps) {
  HANDSHAPE_ASSERT(fps > 0 && std::isfinite(fps), "fps must be positive");
  HANDSHAPE_ASSERT(!seq.keys.empty(), "a sequence has at least one key");
  HANDSHAPE_ASSERT(checkAnimationSize(seq, fps).ok(), "check the animation's size first");
  // (time, is a key), sorted: a key sorts after a grid sample at the same
  // time, so each run of equal times ends with its key.
  std::vector<std::pair<double, bool>> times;
  const double end = seq.duration();
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) / fps;
    if (t > end) break;
    times.emplace_back(t, false);
  }
  for (const SequenceKey& k : seq.keys) times.emplace_back(k.time, true);
  std::sort(times.begin(), times.end());
  // Keep key times exactly; drop grid samples within kMergeSeconds of a key
  // (and exact duplicates).
  std::vector<double> merged;
  bool last_is_key = false;
  for (const auto& [t, key_now] : times) {
    if (!merged.empty() && t - merged.back() < kMergeSeconds) {
      if (key_now && last_is_key) {
        if (t > merged.back()) merged.push_back(t);  // two keys: keep both
      } else if (key_now) {
        merged.back() = t;  // a key replaces the grid sample just before it
        last_is_key = true;
      }
      continue;
    }
    merged.push_back(t);
    last_is_key = key_now;
  }
  // The animation starts at 0 even if a key just after 0 replaced the first
  // grid sample.
  if (merged.front() != 0.0) merged.insert(merged.begin(), 0.0);
  return merged;
}

}  // namespace handshape
