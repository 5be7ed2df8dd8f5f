#pragma once
// Hand landmarks as JSON: the 21 points of MediaPipe Hands (model/digits.h,
// Landmark), one frame or many (docs/file_formats.md, "Landmarks").
//
// Reads what hand trackers write:
//   - tfjs arrays: [[x, y, z] × 21] (one frame) or [[[x, y, z] × 21] × frames],
//     as in tfjs-models' hand-pose-detection test data;
//   - MediaPipe objects: [{"x", "y", "z"} × 21], {"landmark": [...]} (protobuf
//     JSON), result objects with multiHandWorldLandmarks / multiHandLandmarks
//     (legacy Hands, JS), multi_hand_world_landmarks / multi_hand_landmarks
//     (Python), worldLandmarks / landmarks (Tasks HandLandmarker), each one
//     frame, or a JSON array of them (many frames);
//   - the project's envelope "handshape-landmarks/1", which also carries the
//     units, fps, handedness and which points are missing.
// Writes the same three shapes. Errors name the frame and the landmark:
// "frame 12, landmark 4: expected 3 numbers, got 2".

#include "handshape/core/math.h"
#include "handshape/core/result.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/digits.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

inline constexpr std::string_view kLandmarksFormat = "handshape-landmarks/1";
/// Limits of the readers (docs/cli.md, "Limits"): 100,000 frames is about
/// an hour of video at 30 fps; a file of them in MediaPipe's JSON is about
/// 230 MB, so the file limit binds first for MediaPipe results.
inline constexpr std::size_t kMaxLandmarkFrames = 100'000;
inline constexpr std::size_t kMaxLandmarkFileBytes = std::size_t{64} << 20;

/// What the coordinates of a landmark sequence measure.
enum class LandmarkUnits {
  WorldMetres,       ///< MediaPipe world landmarks: metres, origin near the hand's centre
  ImagePixels,       ///< image landmarks in pixels (tfjs keypoints); z in pixel-like units
  ImageNormalized,   ///< MediaPipe image landmarks: x, y in [0, 1] of width and height
  ModelMillimetres,  ///< this project's model: millimetres, palm frame (docs/conventions.md,
                     ///< "Units" and "Frames")
};
/// "world_m", "image_px", "image_normalized", "model_mm": the names files use.
std::string_view name(LandmarkUnits units);
std::optional<LandmarkUnits> landmarkUnitsFromName(std::string_view text);
/// True for the metric units (WorldMetres, ModelMillimetres).
constexpr bool isMetric(LandmarkUnits units) {
  return units == LandmarkUnits::WorldMetres || units == LandmarkUnits::ModelMillimetres;
}

/// One tracked arm point of a frame, in the hand landmarks' units.
struct ArmPoint {
  Vec3 position = Vec3::Zero();
  double confidence = 0;  ///< in [0, 1]; 0 = not observed
  bool present() const { return confidence > 0; }
};

/// The arm points of the hand's side that a body tracker gives with the hand
/// (MediaPipe Holistic's POSE_LANDMARKS, OpenPose BODY_25), in the same
/// frame and units as the hand's 21 landmarks. docs/fitting.md,
/// "Orientation from the arm".
struct ArmLandmarks {
  ArmPoint elbow;           ///< the hand's own side
  ArmPoint shoulder;        ///< the hand's own side
  ArmPoint other_shoulder;  ///< the other side
  bool any() const { return elbow.present() || shoulder.present() || other_shoulder.present(); }
};

/// The 21 landmarks of one frame, in MediaPipe order. A point that the file
/// does not give (null, or a frame with no hand detected) has present = false,
/// confidence 0 and position zero; readers never invent coordinates.
struct LandmarkFrame {
  std::array<Vec3, kLandmarkCount> points{};
  std::array<bool, kLandmarkCount> present{};
  /// Per-point confidence in [0, 1]: 1 for a given point unless the file
  /// states one ("confidence" in the envelope), 0 for a missing point.
  /// MediaPipe's per-point "visibility"/"presence" fields are not read: the
  /// hand landmark model leaves them unset (0), which would read as "absent".
  std::array<double, kLandmarkCount> confidence{};
  /// Handedness as the file labels it, if it does. Legacy MediaPipe Hands
  /// labels assume a mirrored (selfie) image; Tasks labels the subject's hand.
  /// Stored as given, never reinterpreted.
  std::optional<Side> handedness;
  double handedness_score = 0;  ///< the label's score, when given
  /// The arm points, when the file gives them (pose-format files with a body
  /// component; the envelope's "arm"); nullopt: none.
  std::optional<ArmLandmarks> arm{};

  /// A frame with every point present (confidence 1).
  static LandmarkFrame full(const std::array<Vec3, kLandmarkCount>& points);
  bool handPresent() const;  ///< any point present
  int presentCount() const;
};

/// A sequence of landmark frames with their units.
struct LandmarkSequence {
  LandmarkUnits units = LandmarkUnits::WorldMetres;
  std::optional<double> fps;  ///< frames per second, if the file gives it
  /// The hand's label if every labelled frame agrees (see LandmarkFrame).
  std::optional<Side> handedness;
  std::vector<LandmarkFrame> frames;
};

/// Which landmark set to take from a MediaPipe result that has both.
enum class LandmarkSpace { Auto, World, Image };

/// Options of the readers. Defaults read any of the shapes above.
struct LandmarkReadOptions {
  /// World or image landmarks from result objects. Auto = world if present
  /// (metric, what fitting needs), else image.
  LandmarkSpace space = LandmarkSpace::Auto;
  /// Units of bare arrays and {x, y, z} lists, which do not say. Unset =
  /// infer: pixels if any |x| or |y| exceeds 2, otherwise world metres (a
  /// hand spans < 0.3 m; normalised image data must then be declared).
  /// Result objects and the envelope always say, and a contradicting value
  /// here is an error.
  std::optional<LandmarkUnits> units{};
  /// In a result with several hands: the hand with this label ("Left" /
  /// "Right" as the file gives it); a frame without it reads as missing. Unset
  /// = the hand at `hand_index`.
  std::optional<Side> hand_label{};
  int hand_index = 0;  ///< which detected hand, when hand_label is unset; >= 0
};

/// Parses landmark JSON text (any shape above). Errors name where:
/// "frame 12, landmark 4: expected 3 numbers, got 2"; invalid JSON names the
/// byte; NaN/Infinity literals are reported as non-finite numbers.
Result<LandmarkSequence> parseLandmarks(std::string_view text,
                                        const LandmarkReadOptions& options = {});
/// Validates an already-parsed JSON value.
Result<LandmarkSequence> landmarksFromJson(const nlohmann::json& value,
                                           const LandmarkReadOptions& options = {});
/// Reads a file ("-" = standard input); errors start with the path.
Result<LandmarkSequence> readLandmarksFile(const std::string& path,
                                           const LandmarkReadOptions& options = {});

/// Shapes the writer produces.
enum class LandmarkShape {
  MediaPipe,  ///< result objects: {"multiHandWorldLandmarks": [[{x,y,z} × 21]], "multiHandedness":
              ///< [...]}
  Arrays,     ///< tfjs arrays: [[[x, y, z] × 21] × frames]
  Envelope,   ///< "handshape-landmarks/1": units, fps, handedness, frames, confidence
};

/// Options of the writer.
struct LandmarkWriteOptions {
  LandmarkShape shape = LandmarkShape::MediaPipe;
  /// Write a single frame without the enclosing frame list (MediaPipe and
  /// Arrays shapes; the envelope always has "frames"). Asserts one frame.
  bool single_frame = false;
};

/// The JSON of a sequence in the chosen shape. MediaPipe and Arrays cannot
/// say that a point is missing, so a missing point is written as null (this
/// reader reads it back as missing); a frame with no hand is an empty hand
/// list (MediaPipe) or null (Arrays). MediaPipe's result keys exist only for
/// world metres ("multiHandWorldLandmarks") and normalised image coordinates
/// ("multiHandLandmarks"): writing other units in that shape is an error.
Result<nlohmann::json> landmarksToJson(const LandmarkSequence& sequence,
                                       const LandmarkWriteOptions& options = {});

/// The model's 21 landmarks of a pose (mm, palm frame or the pose's root) as
/// a frame in `units`: WorldMetres divides by 1000, ModelMillimetres copies.
/// Asserts a metric unit.
LandmarkFrame landmarkFrameFromPose(const HandPose& pose, Side side,
                                    LandmarkUnits units = LandmarkUnits::WorldMetres);
/// Converts between the metric units (metres <-> millimetres). Asserts both
/// units are metric; image coordinates have no metric scale.
LandmarkSequence convertUnits(const LandmarkSequence& sequence, LandmarkUnits units);

}  // namespace handshape
