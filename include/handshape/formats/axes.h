#pragma once
// The axes of the exported files (glTF, BVH), in one place
// (docs/conventions.md, "Export axes").
//
// glTF 2.0 is Y-up, right-handed, metres, +Z the asset's front; BVH has no
// axis convention but its readers assume Y-up. The hand is exported upright
// and facing the viewer: the fingers point up (+Y), the palm faces the front
// (+Z), and the thumb of a right hand points to +X (the viewer's right, as a
// signer's right hand looks to the person watching):
//
//   x_file = y_palm (toward the thumb)
//   y_file = z_palm (toward the fingers)
//   z_file = x_palm (out of the palm)
//
// This is a proper rotation (a cyclic permutation, det +1), so winding and
// handedness survive.

#include "handshape/controls/orientation.h"
#include "handshape/core/math.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

namespace handshape {

/// The rotation taking palm-frame coordinates to file (Y-up) coordinates.
inline Mat3 palmToYUp() {
  Mat3 a;
  a << 0, 1, 0,  //
      0, 0, 1,   //
      1, 0, 0;
  return a;
}

/// The root transform (palm frame of the citation hand) that turns a hand
/// with `orientation` from the citation form, about the wrist: exported
/// through palmToYUp, its palm's axes come out as
/// orientation.signerFromPalm() (the signer's space is the files' space,
/// docs/conventions.md, "Orientation"). Identity for the citation form.
inline Transform orientationRoot(const HandOrientation& orientation) {
  return {palmToYUp().transpose() * orientation.signerFromPalm(), Vec3::Zero()};
}

/// The pose options of a hand held as `orientation` says, for the exporters:
/// the root of orientationRoot, moved so that the wrist's centre is at
/// `position` (the signer's space, mm: the files' axes), and the wrist's
/// angles clamped to the model's ranges (clampWrist), which place
/// HandPose::forearm behind the palm.
inline PoseOptions heldPoseOptions(const HandModel& model, Side side,
                                   const HandOrientation& orientation,
                                   const Vec3& position = Vec3::Zero()) {
  Transform root = orientationRoot(orientation);
  root.translation = palmToYUp().transpose() * position;
  return {.side = side, .root = root, .wrist = clampWrist(model.limits(), orientation.wrist)};
}

}  // namespace handshape
