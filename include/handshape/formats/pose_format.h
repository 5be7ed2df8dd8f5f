#pragma once
// pose-format `.pose` files: the binary pose format of the sign language
// processing ecosystem (sign-language-processing/pose), read-only
// (docs/file_formats.md, "pose-format files").
//
// A header (version, image dimensions, components with their point names,
// limbs and colours) and a body of float32 frames × people × points × dims
// plus one confidence per point. Header versions 0.0, 0.1 and 0.2 are read,
// each with its own body layout. Every count is checked against the bytes
// left in the file before anything is allocated; a truncated or malformed
// file is an Error naming the byte offset: "offset 2716: file ends inside the
// number of people (needs 2 bytes, 1 left)".

#include "handshape/core/file_io.h"
#include "handshape/core/result.h"
#include "handshape/formats/landmarks.h"
#include "handshape/model/digits.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// Largest `.pose` file read (docs/cli.md, "Limits"): the shared MediaPipe
/// Holistic files hold 2.8 KB a frame, so 256 MiB is about an hour at 25 fps.
inline constexpr std::size_t kMaxPoseFileBytes = 256 * kMiB;

/// One component of the header: a named set of points ("LEFT_HAND_LANDMARKS",
/// 21 points), the letters of its point format ("XYZC": coordinates then the
/// confidence), and the skeleton's limbs and colours (kept, not used here).
struct PoseComponent {
  std::string name;
  std::string format;
  std::vector<std::string> points;
  std::vector<std::array<std::uint16_t, 2>> limbs;
  std::vector<std::array<std::uint16_t, 3>> colors;
};

/// The header of a `.pose` file.
struct PoseHeader {
  float version = 0;                               ///< as stored: 0, 0.1 or 0.2 (a float32)
  std::uint16_t width = 0, height = 0, depth = 0;  ///< of the source video, pixels
  std::vector<PoseComponent> components;
  /// Coordinates per point in the body: the longest component format minus
  /// its confidence letter, as the reference reader defines it.
  std::size_t dims = 0;
  std::size_t totalPoints() const;
  /// The index of the component's first point among all points, or nullopt.
  std::optional<std::size_t> componentOffset(std::string_view name) const;
  const PoseComponent* component(std::string_view name) const;
};

/// A whole `.pose` file. Coordinates are as stored (for MediaPipe Holistic:
/// pixels in x and y, see poseHandLandmarks for z).
struct PoseFile {
  PoseHeader header;
  double fps = 0;
  std::size_t frames = 0;
  /// People per frame. Version 0.0 stores a count per frame; like the
  /// reference reader, only the first person is kept (zeros when none).
  std::size_t people = 0;
  /// [frame][person][point][dim], header.dims per point.
  std::vector<float> data;
  /// [frame][person][point]; 0 = not detected.
  std::vector<float> confidence;

  float coordinate(std::size_t frame, std::size_t person, std::size_t point, std::size_t dim) const;
  float pointConfidence(std::size_t frame, std::size_t person, std::size_t point) const;
};

/// Parses the bytes of a `.pose` file. Errors name the byte offset.
Result<PoseFile> parsePoseFile(std::string_view bytes);
/// Reads a file ("-" = standard input) of at most kMaxPoseFileBytes; errors
/// start with the path.
Result<PoseFile> readPoseFile(const std::string& path);

/// The hand components a `.pose` file may hold, in MediaPipe Hands' 21-point
/// order: MediaPipe Holistic's LEFT_HAND_LANDMARKS / RIGHT_HAND_LANDMARKS and
/// OpenPose's hand_left_keypoints_2d / hand_right_keypoints_2d. The side is
/// the signer's own hand, as the component names it.
std::optional<std::string_view> poseHandComponent(const PoseHeader& header, Side side);

/// Options of poseHandLandmarks.
struct PoseHandOptions {
  std::size_t person = 0;  ///< which person of each frame
  /// Also read the arm points of the hand's side (LandmarkFrame::arm) from a
  /// body component: MediaPipe Holistic's POSE_LANDMARKS or OpenPose's
  /// pose_keypoints_2d, found by their point names (the hand's wrist,
  /// elbow, shoulder, the other shoulder).
  bool arm = true;
  /// Where the arm points' depth comes from (docs/fitting.md, "Orientation
  /// from the arm").
  enum class ArmDepth {
    /// The body component's z, times the width like the hand's. MediaPipe
    /// Pose's z is its weakest output: on the shared files it puts the
    /// elbow 1-2 image widths nearer the camera than the wrist.
    Stored,
    /// From the image lengths and an adult's arm proportions: the elbow
    /// lies `forearm_per_palm` palm lengths (the sequence's median wrist to
    /// middle-finger MCP distance, 3D) from the wrist, behind it (farther
    /// from the camera, as for a hand held in front of the body), so its
    /// depth offset is sqrt(L² - d²) for an image distance d (0 when d ≥ L);
    /// the shoulder likewise `upper_arm_per_palm` from the elbow, behind
    /// it; the other shoulder at the shoulder's depth (a signer facing the
    /// camera).
    Lengths,
  };
  ArmDepth arm_depth = ArmDepth::Lengths;
  /// Forearm (elbow to wrist) and upper arm (shoulder to elbow) lengths per
  /// palm length (wrist to middle-finger MCP in MediaPipe's skeleton, the
  /// length imageHandScale uses). Drillis & Contini's segment lengths
  /// (1966, as tabulated in Winter, Biomechanics and Motor Control of Human
  /// Movement), per body height: hand 0.108, forearm 0.146, upper arm
  /// 0.186, so forearm 1.35 and upper arm 1.72 hand lengths; the standard
  /// model's palm is 0.446 of its hand length (docs/fitting.md).
  double forearm_per_palm = 3.03;
  double upper_arm_per_palm = 3.86;
};

/// One hand of a `.pose` file as a landmark sequence in ImagePixels: x and y
/// as stored; z multiplied by the header's width, because MediaPipe's z is in
/// units of the image width and pose-format stores it unscaled (its
/// utils/holistic.py writes x·width, y·height, z; measured on the shared
/// files, the hand's z spans 0.06-0.11 against 200-300 in x and y), so that
/// the three axes share one unit; each frame's z is taken from the mean of
/// its present points (the shared files add a constant 625). A component without z (OpenPose 2D)
/// has z = 0. Confidence is the point's weight; a point with confidence 0
/// or a non-finite coordinate is missing. handedness = the component's side.
/// With PoseHandOptions::arm and a body component that names the side's
/// wrist and elbow, each frame whose hand wrist and body wrist are present
/// gets LandmarkFrame::arm: elbow and shoulders (those present), each at the
/// hand's wrist landmark plus its offset from the body's wrist point (x, y
/// as stored, z times the width like the hand's), so that they share the
/// hand's frame whatever the origins of the body's and the hand's z.
/// Errors: no hand component for the side, not 21 points, no such person.
Result<LandmarkSequence> poseHandLandmarks(const PoseFile& file, Side side,
                                           const PoseHandOptions& options = {});

/// An isotropic scale from image units to millimetres for one hand
/// (docs/fitting.md, "Image coordinates"): the median over frames of the
/// wrist to middle-finger MCP distance (landmarks 0 and 9, in 3D) is set to
/// `palm_length_mm`. The fitter then fits the hand's size within its bounds;
/// the shape (angles) does not depend on this factor, the reported hand
/// length does.
struct ImageHandScale {
  double mm_per_unit = 0;
  double median_palm_units = 0;  ///< the measured median, in the input's units
  std::size_t frames_used = 0;   ///< frames with both points present
};
/// Errors when no frame has both points, or the median is not positive.
Result<ImageHandScale> imageHandScale(const LandmarkSequence& sequence, double palm_length_mm);
/// The sequence multiplied by `mm_per_unit`, in WorldMetres (the units the
/// fitter takes for MediaPipe's skeleton). Missing points stay missing.
LandmarkSequence scaledToWorldMetres(const LandmarkSequence& sequence, double mm_per_unit);

}  // namespace handshape
