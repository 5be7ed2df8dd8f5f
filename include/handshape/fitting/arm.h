#pragma once
// Orientation from the arm (docs/fitting.md, "Orientation from the arm"):
// the wrist's angles and the hand's orientation in the signer's space, read
// off a fitted palm frame and tracked arm points (elbow, shoulders).
//
// The elbow does not constrain the hand's own landmarks: the hand's 21
// landmarks fix the palm frame whatever the forearm does (the wrist is a
// joint, the palm rotates freely on it within its limits), so the hand fit
// is made first, unchanged, and the arm is read against its palm frame in
// closed form. The forearm's long axis in the palm frame depends on flexion
// and deviation only (R_z(-pronation) leaves z alone, docs/conventions.md
// "Wrist and forearm"), so the elbow alone fixes those two; the forearm's
// rotation needs a reference for the forearm's roll, the plane of shoulder,
// elbow and wrist.

#include "handshape/controls/orientation.h"
#include "handshape/core/math.h"
#include "handshape/model/digits.h"
#include "handshape/model/joint_limits.h"

#include <optional>
#include <string>
#include <string_view>

namespace handshape {

/// One tracked arm point in the hand landmarks' world frame, mm. weight 0 =
/// not observed (its position is ignored).
struct ObservedArmPoint {
  Vec3 position_mm = Vec3::Zero();
  double weight = 0;
  bool present() const { return weight > 0; }
};

/// The arm points of the hand's side that a body tracker gives alongside the
/// hand (MediaPipe Holistic / Pose, OpenPose BODY_25), in the same world
/// frame as the hand's landmarks. Missing = weight 0.
struct ObservedArm {
  ObservedArmPoint elbow;           ///< the hand's own side
  ObservedArmPoint shoulder;        ///< the hand's own side
  ObservedArmPoint other_shoulder;  ///< the other side (with `shoulder`: the signer's left-right)
};

/// Where the signer's space (docs/conventions.md, "Orientation": +X the
/// signer's left, +Y up, +Z forward) came from.
enum class SignerFrameSource {
  /// Both shoulders: +X along the shoulder line toward the signer's left,
  /// +Y the camera's up made perpendicular to it, +Z = X × Y.
  Shoulders,
  /// The camera's axes, for a signer who faces the camera: the world frame
  /// is taken to be MediaPipe's camera frame (x to the image's right, y
  /// down, z away from the camera), so +X = +x (the signer's left appears on
  /// the image's right), +Y = -y, +Z = -z.
  Camera,
};
std::string_view name(SignerFrameSource s);

/// Settings of the arm reading, with their defaults.
struct ArmFitOptions {
  /// The forearm's rotation is read from the plane of shoulder, elbow and
  /// wrist; below this angle between the upper arm and the forearm (degrees;
  /// 0 = a straight elbow) that plane is too ill-defined to be a reference
  /// and the rotation is not read. 20 degrees: a 1 cm error of a tracked
  /// point across a 25 cm forearm turns the plane by about 7 degrees there.
  double min_elbow_bend_deg = 20.0;
  /// An elbow closer to the wrist than this (mm) gives no forearm direction.
  double min_forearm_length_mm = 30.0;
};

/// What the arm says about one fitted frame.
struct ArmFit {
  /// The wrist's angles clamped to the joint limits (model/joint_limits.h).
  /// forearm_rotation is 0 when !forearm_rotation_known.
  WristAngles wrist;
  /// The angles as read, before the clamp.
  WristAngles unclamped;
  bool clamped = false;                 ///< some angle was outside its limits
  bool forearm_rotation_known = false;  ///< a shoulder present and the elbow bent enough
  /// The angle between the upper arm and the forearm, degrees (0 = straight);
  /// nullopt without a shoulder.
  std::optional<double> elbow_bend_deg;
  /// The hand in the signer's space: fingers (palm z) and palm (palm x)
  /// directions, and `wrist`.
  HandOrientation orientation;
  SignerFrameSource signer_frame = SignerFrameSource::Camera;
};

/// The signer's space from the world (rows: the signer's X, Y, Z in world
/// coordinates): from both shoulders when present, else the camera's axes
/// (SignerFrameSource). `side` is the hand's side (which shoulder is which).
Mat3 signerFromWorld(const ObservedArm& arm, Side side, SignerFrameSource* source = nullptr);

/// The wrist angles that put the forearm's long axis along `forearm_in_palm`
/// (a unit vector in the right hand's palm frame, from the elbow toward the
/// wrist): flexion = asin(-u_x), deviation = atan2(-u_y, u_z), the inverse
/// of forearmFromPalm's z row. Degrees; forearm_rotation 0.
WristAngles wristFromForearmAxis(const Vec3& forearm_in_palm);

/// Reads the arm against a fitted palm frame (`world_from_palm`: HandFit's
/// root; the wrist landmark at its origin) of a `side` hand. nullopt when the
/// elbow is missing or too close to the wrist.
std::optional<ArmFit> fitArm(const Transform& world_from_palm, Side side, const ObservedArm& arm,
                             const JointLimits& limits, const ArmFitOptions& options = {});

}  // namespace handshape
