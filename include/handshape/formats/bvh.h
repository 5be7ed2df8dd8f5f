#pragma once
// Biovision BVH: the hand's skeleton and motion for animation packages
// (docs/file_formats.md, "BVH").
//
// The writer emits the forearm as the ROOT (its origin the wrist's centre,
// docs/conventions.md, "Wrist and forearm"), one joint per body below it (the
// palm's rotation is the wrist's), an End Site at each fingertip, and one
// motion line per frame. BVH has no rest rotations, only
// translational OFFSETs, so every body's rest rotation (the fingers' radiation
// and convergence twist q_i, §3.1; the thumb's rest twist, docs/model.md) is
// baked into each frame's rotation channels: a channel set is the body's whole
// rotation relative to its parent. With every channel zero the hand is flat,
// fingers along +Y.
//
// Axes: the file is Y-up like glTF, with the same mapping from the palm frame
// (docs/conventions.md): BVH x = palm y (toward the thumb), BVH y = palm z
// (toward the fingers), BVH z = palm x (out of the palm). Lengths are scaled
// by BvhSettings::units_per_mm (centimetres by default).
//
// Channel orders are chosen per joint so that the middle Euler angle stays
// far from ±90° over the whole range of motion (no gimbal lock): fingers
// Z Y X (spread, twist, bend: the middle angle is the small twist), thumb
// Y X Z (the metacarpal's middle angle stays within 40° over the CMC's
// ranges), the palm (the wrist) Y X Z = forearm rotation, flexion,
// deviation, the forearm (root) Z Y X.

#include "handshape/core/math.h"
#include "handshape/core/result.h"
#include "handshape/formats/axes.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// Joint names in the file.
enum class BvhNaming {
  Model,   ///< this project's body names: palm, thumb_metacarpal, index_proximal, ...
  Mixamo,  ///< RightHand, RightHandThumb1..3, RightHandIndex1..3, ... (Left... for a left hand)
};

/// Settings of the BVH writer.
struct BvhSettings {
  /// Output length units per millimetre: 0.1 = centimetres (default; the
  /// usual mocap unit), 1 = millimetres, 0.001 = metres. > 0.
  double units_per_mm = 0.1;
  BvhNaming naming = BvhNaming::Model;
  /// Decimal places of the motion values (degrees) and offsets.
  int decimals = 6;
};

/// The joint names used for `naming` and `side`, in Body order.
std::array<std::string, kBodyCount> bvhJointNames(BvhNaming naming, Side side);

/// The forearm's joint name, the file's ROOT: "forearm", or Mixamo's
/// RightForeArm / LeftForeArm.
std::string bvhForearmName(BvhNaming naming, Side side);

/// Writes a BVH of `poses` (each from forwardKinematics with `side`; the
/// forearm's transform, HandPose::forearm, goes into the root channels and
/// the palm's relative to it into the palm's).
/// The hierarchy is the model's (offsets from its geometry). `frame_time` in
/// seconds, > 0. Asserts at least one pose and valid settings.
std::string writeBvh(const HandModel& model, Side side, std::span<const HandPose> poses,
                     double frame_time, const BvhSettings& settings = {});
/// One frame of a handshape (frame time 1/30 s).
std::string bvhFromHandshape(const HandModel& model, const Handshape& handshape,
                             const BvhSettings& settings = {});
/// A sequence sampled at `fps` (BVH needs a uniform frame time): frames at
/// i / fps for i = 0 .. ceil(duration · fps), the last holding the final key.
std::string bvhFromSequence(const HandModel& model, const HandshapeSequence& sequence, double fps,
                            const BvhSettings& settings = {});

/// One rotation or position channel of a BVH joint.
enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

/// A joint as read from a BVH file.
struct BvhJoint {
  std::string name;
  int parent = -1;  ///< index into BvhClip::joints; -1 for the root
  Vec3 offset = Vec3::Zero();
  std::vector<BvhChannel> channels;
  std::optional<Vec3> end_site;  ///< the End Site's offset, for a leaf
};

/// A BVH file as read: joints in file (depth-first) order, and the motion.
struct BvhClip {
  std::vector<BvhJoint> joints;
  double frame_time = 0;  ///< seconds
  /// One row per frame, every channel value in declaration order (degrees for
  /// rotations, file units for positions).
  std::vector<std::vector<double>> frames;
  std::size_t channelCount() const;
};

/// Parses BVH text. Errors name the line: "line 12: expected OFFSET x y z",
/// "frame 3 (line 40): expected 51 values, got 50".
Result<BvhClip> parseBvh(std::string_view text);
Result<BvhClip> readBvhFile(const std::string& path);

/// World positions of every joint (and then every End Site, in joint order)
/// at `frame`, in file units and axes: for each joint, parent · T(offset) ·
/// R(channels in listed order). Asserts a valid frame index.
struct BvhPositions {
  std::vector<Vec3> joints;     ///< one per joint
  std::vector<Vec3> end_sites;  ///< one per joint with an End Site, in joint order
};
BvhPositions bvhPositions(const BvhClip& clip, std::size_t frame);

}  // namespace handshape
