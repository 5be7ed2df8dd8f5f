#pragma once
// A timed sequence of handshapes, "handshape-sequence/1" (docs/file_formats.md):
// what the animation exporters (glTF, BVH, landmarks) sample.
//
//   {"format": "handshape-sequence/1", "name": "abc", "hand": "right",
//    "interpolation": "smooth",
//    "keys": [{"time": 0.0, "handshape": "a"},
//             {"time": 0.4, "handshape": {"index": {"bend": 90}, ...}}]}
//
// A key's handshape is an inline handshape/1 object or a name that a resolver
// (the handshape library, connected by the caller) turns into a handshape.
// Times are seconds, >= 0, strictly increasing. Sampling interpolates the 16
// *controls* between keys, never joint angles, so that the paper's
// correlations (§3.3, §4: DIP = 2/3 hook, PIP = max(bend, hook), the thumb's
// opposition twist) hold at every instant of the animation.

#include "handshape/controls/controls.h"
#include "handshape/core/result.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/model/hand_model.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

inline constexpr std::string_view kHandshapeSequenceFormat = "handshape-sequence/1";

// Limits (docs/cli.md, "Limits"): an hour of animation at up to 1000 frames
// per second, and at most kMaxAnimationFrames frames in all, so that an
// export's memory and time are bounded by its input's size.
inline constexpr std::size_t kMaxSequenceKeys = 100'000;
inline constexpr double kMaxSequenceSeconds = 3600.0;
inline constexpr double kMaxAnimationFps = 1000.0;
inline constexpr std::size_t kMaxAnimationFrames = 200'000;
inline constexpr std::size_t kMaxSequenceFileBytes = 16 << 20;

/// How controls move between two keys.
enum class Interpolation {
  Linear,  ///< constant speed from key to key (C0 at keys)
  Smooth,  ///< per segment smoothstep 3u² - 2u³: starts and stops at rest (C1)
  Step,    ///< holds each key until the next (for inspecting the key shapes)
  /// Per control, a monotone cubic Hermite spline through every key
  /// (Fritsch & Carlson 1980, the PCHIP tangents): C1 across keys, so a
  /// waypoint is passed without stopping, and never beyond the keys' values,
  /// so a control only reverses at a key where the keys themselves turn. A key
  /// equal to its neighbour (a hold) and the first and last keys have zero
  /// velocity. What `handshape spell` writes (docs/animation.md).
  Monotone,
};
std::string_view name(Interpolation interpolation);

/// One key: a handshape at a time.
struct SequenceKey {
  double time = 0;        ///< seconds from the start of the sequence, >= 0
  Handshape handshape;    ///< resolved controls (the name reference, if any, below)
  std::string reference;  ///< the library name the key referred to; empty if inline
  /// The root trajectory: where the wrist's centre (the palm's origin) is, in
  /// the signer's space (docs/conventions.md, "Orientation"), mm. Unset: the
  /// origin, which is where a sequence without a trajectory holds the hand.
  std::optional<Vec3> position{};
};

/// Bound on a key's position, mm: a hand moves within arm's reach.
inline constexpr double kMaxPositionMm = 10'000.0;

/// A validated sequence: at least one key, times strictly increasing.
struct HandshapeSequence {
  std::string name;  ///< optional, free text
  Side side = Side::Right;
  Interpolation interpolation = Interpolation::Linear;
  std::vector<SequenceKey> keys;
  double duration() const { return keys.empty() ? 0.0 : keys.back().time; }
  /// Whether any key has a position (the exporters then animate the root's
  /// translation).
  bool hasTrajectory() const;
};

/// `handshape` as posed for `side`: the same shape (a left hand mirrors its
/// landmarks in the palm frame, docs/conventions.md, "Left hand"), and its
/// orientation, when it has one, mirrored for the other hand
/// (mirroredOrientation) when `side` differs from the handshape's own. The
/// one rule every command that overrides the hand (--hand) follows.
Handshape handshapeForSide(const Handshape& handshape, Side side);

/// Resolves a handshape name ("a", "bent_v") to a handshape, or an Error
/// naming why not. The handshape library provides one; the CLI connects it.
using HandshapeResolver = std::function<Result<Handshape>(std::string_view name)>;

/// `sequence` as posed for `side`: every key's handshape through
/// handshapeForSide from the sequence's side, and for the other hand the
/// positions mirrored left to right (X → −X) like the orientations.
HandshapeSequence sequenceForSide(const HandshapeSequence& sequence, Side side);

/// Parses sequence JSON. A key that names a handshape needs `resolver`; with
/// none, the error says so. Errors name the key: "keys[3].time: ...".
Result<HandshapeSequence> parseHandshapeSequence(std::string_view text,
                                                 const HandshapeResolver& resolver = {});
Result<HandshapeSequence> handshapeSequenceFromJson(const nlohmann::json& value,
                                                    const HandshapeResolver& resolver = {});
/// The canonical JSON: keys that came from a name are written as that name,
/// the others inline.
nlohmann::json toJson(const HandshapeSequence& sequence);

/// The controls at `time` seconds: each key's controls clamped to their
/// ranges (controlRange), then interpolated. Before the first key and after
/// the last, the nearest key holds. Asserts a non-empty sequence and a finite
/// time.
HandshapeControls sampleControls(const HandModel& model, const HandshapeSequence& sequence,
                                 double time);

/// The hand's orientation at `time` seconds (docs/conventions.md,
/// "Orientation"): each key's handshape's orientation (the citation form when
/// it has none), the rotation slerped between keys (held by Step, eased by
/// smoothstep for Smooth and Monotone so that it starts and stops at the keys,
/// linear for Linear), the wrist's angles interpolated alike. Before the first
/// key and after the last, the nearest key holds.
HandOrientation sampleOrientation(const HandshapeSequence& sequence, double time);

/// The wrist's centre at `time` seconds (SequenceKey::position, the origin
/// for a key without one), each coordinate interpolated as the controls are
/// (linear, smoothstep, step or monotone). Before the first key and after the
/// last, the nearest key holds.
Vec3 samplePosition(const HandshapeSequence& sequence, double time);

/// Ok if sampling `sequence` at `fps` stays within the limits above (fps in
/// (0, kMaxAnimationFps], at most kMaxAnimationFrames samples, grid and keys
/// together); otherwise an Error naming the limit. The exporters assert it.
Status checkAnimationSize(const HandshapeSequence& sequence, double fps);

/// Sample times for a keyframed animation (glTF) at `fps` frames per second:
/// the grid 0, 1/fps, ... up to the last key, merged with every key's own
/// time so each key shape is hit exactly; grid samples closer than 1 ms to a
/// key are dropped. Strictly increasing, starting at 0 and ending at the last
/// key's time; a sequence whose only key is at 0 gives {0}. Asserts fps > 0.
std::vector<double> animationTimes(const HandshapeSequence& sequence, double fps);

}  // namespace handshape
