#pragma once
// MediaPipe Holistic results as JSON (docs/file_formats.md, "MediaPipe
// Holistic JSON"): what the MediaPipe JS / Python solutions give per frame,
// saved as one object (one frame), an array of them, or {"frames": [...]}
// with an optional "fps", "width" and "height" (the image size, pixels).
//
// Each frame has `poseLandmarks` (33 points, MediaPipe Pose's order),
// `leftHandLandmarks` and `rightHandLandmarks` (21 points, MediaPipe Hands'
// order), each a list of {x, y, z[, visibility]} in normalised image
// coordinates; also accepted are the Tasks HolisticLandmarker's nesting (a
// list per detected person: the first is read), protobuf JSON
// ({"landmark": [...]}) and the Python names (pose_landmarks,
// left_hand_landmarks, ...). `poseWorldLandmarks` (the JS solution's
// minified `za`) is checked but not used: the hands have no world landmarks
// to share its frame with. `faceLandmarks` and any other member (the JS
// result's image, segmentation mask) are ignored. A hand that is null,
// absent or [] was not detected in that frame.
//
// The result is read into the same in-memory form as a `.pose` file of
// MediaPipe Holistic (POSE_LANDMARKS, LEFT_HAND_LANDMARKS,
// RIGHT_HAND_LANDMARKS; x·width, y·height in pixels, z unscaled, as
// pose-format's holistic.py stores them), so poseHandLandmarks gives its
// hands, sides and arm points exactly as for a `.pose` file. Errors name the
// frame and the field: "frame 3, leftHandLandmarks: expected 21 landmarks,
// got 20"; "frame 0, poseLandmarks[15].x: not a finite number".

#include "handshape/core/file_io.h"
#include "handshape/core/result.h"
#include "handshape/formats/pose_format.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace handshape {

/// Largest Holistic JSON file read (docs/cli.md, "Limits"): with its face
/// (468 points) a frame is about 40 KB of JSON, so 256 MiB (as for `.pose`
/// files) is about 6,500 frames; without the face, about 5 KB a frame.
inline constexpr std::size_t kMaxHolisticFileBytes = 256 * kMiB;
/// Points of MediaPipe Pose's body (poseLandmarks).
inline constexpr std::size_t kHolisticPosePoints = 33;

/// A Holistic JSON file read into the form of a `.pose` file.
struct HolisticFile {
  /// Components POSE_LANDMARKS (33), LEFT_HAND_LANDMARKS, RIGHT_HAND_LANDMARKS
  /// (21 each), format "XYZC", one person; fps 0 when the file gives none.
  PoseFile pose;
  /// True when the file gives "width" and "height". Without them the header
  /// is a 1 × 1 image: x, y and z stay normalised, which is one isotropic
  /// unit only for a square image (docs/fitting.md, "Image coordinates").
  bool image_size = false;
};

/// True when `value` has the shape of Holistic results: an object with a
/// Holistic member (poseLandmarks, leftHandLandmarks, rightHandLandmarks,
/// faceLandmarks, poseWorldLandmarks, za or their Python names), or an array
/// or {"frames": [...]} whose first non-null frame is one. The hand
/// landmark readers' shapes (landmarks.h) never are.
bool looksLikeHolisticJson(const nlohmann::json& value);

/// Validates parsed Holistic JSON. Confidence: a pose point's visibility
/// (clamped to [0, 1]; 1 when absent), a hand point's 1 (MediaPipe leaves
/// hand visibility unset, landmarks.h); a null landmark is missing.
Result<HolisticFile> holisticFromJson(const nlohmann::json& value);
/// Parses the text; invalid JSON names the byte; NaN / Infinity literals
/// (Python's json writes them) are reported as non-finite numbers.
Result<HolisticFile> parseHolisticJson(std::string_view text);
/// For a reader that takes several JSON formats (`handshape fit`): the
/// Holistic file when `text` is JSON of that shape (looksLikeHolisticJson),
/// nullopt when it is not Holistic or not JSON at all (another reader then
/// reports what is wrong with it).
std::optional<Result<HolisticFile>> parseIfHolisticJson(std::string_view text);
/// Reads a file ("-" = standard input) of at most kMaxHolisticFileBytes;
/// errors start with the path.
Result<HolisticFile> readHolisticJsonFile(const std::string& path);

/// The Holistic JSON of frames [first, first + count) of a MediaPipe
/// Holistic `.pose` file: {"fps", "width", "height", "frames": [{
/// poseLandmarks with visibility = the stored confidence, leftHandLandmarks,
/// rightHandLandmarks (absent when not detected)}]}, x / width, y / height,
/// z as stored. Body points the file does not keep (it may keep a subset,
/// by name) are written at 0 with visibility 0. How
/// tests/data/holistic/mediapipe_holistic.json was made from the shared
/// recording. Errors when a component is missing, a hand has not 21 points,
/// or the range is out of the file.
Result<nlohmann::json> holisticJsonFromPose(const PoseFile& file, std::size_t first,
                                            std::size_t count);

}  // namespace handshape
