#pragma once
// The implicit hand surface (private to src/mesh): a signed distance-like
// function, negative inside, built from primitives attached to the 16 bodies
// of a posed hand. See hand_field.cpp for the shapes and their numbers.

#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <vector>

namespace handshape::mesh_detail {

/// Parts of the hand for weighting: the palm (with wrist) and the five digits.
enum Part : int { kPalmPart = 0, kThumbPart = 1, kIndexPart = 2 };  // fingers 2..5
inline constexpr int kPartCount = 6;

/// A joint between two bodies, for weights blended along the bone: the
/// child's frame, and where (along its z, mm) and over what half-width the
/// weight passes from the parent to the child.
struct JointBlend {
  int parent = 0;
  int child = 0;
  double centre = 0;      ///< mm along the child's z from its origin
  double half_width = 1;  ///< mm
};

class HandField {
 public:
  /// Places the primitives on `pose` (the sculpt pose). `forearm_per_hl` is
  /// the forearm stub's length.
  HandField(const HandModel& model, const HandPose& pose, double forearm_per_hl);

  /// The surface function, mm: < 0 inside.
  double value(const Vec3& p) const;
  /// Each part's own function (palm alone, each digit alone).
  std::array<double, kPartCount> partValues(const Vec3& p) const;
  /// Unit gradient of value() by central differences.
  Vec3 normal(const Vec3& p) const;
  /// 0..1 nail coverage at a surface point.
  double nail(const Vec3& p) const;

  /// Bounds of every primitive, mm.
  Vec3 lower() const { return lower_; }
  Vec3 upper() const { return upper_; }
  /// Joint blends of digit d (1 thumb .. 5 pinky), proximal first (3 each).
  const std::array<JointBlend, 3>& joints(int digit) const {
    return joints_[static_cast<std::size_t>(digit - 1)];
  }
  const HandPose& pose() const { return pose_; }
  /// The thenar eminence's own function (a primitive of the palm part, placed
  /// in the thumb metacarpal's frame of the sculpt pose), mm.
  double thenarValue(const Vec3& p) const;

  /// How fast the weight passes from the palm to a digit across the surface
  /// between them (mm of difference between their part values).
  double palmSoftness(int digit) const { return digit == kThumbPart ? 8.0 : 4.0; }

 private:
  enum class Kind { Capsule, Ellipsoid, Slab, NailPlate };
  struct Primitive {
    Kind kind = Kind::Capsule;
    int body = 0;
    // Capsule / nail plate: segment a-b on the local z axis with radii
    // ra, rb; local x is scaled by x_scale (a flatter cross-section).
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
    double ra = 0, rb = 0, x_scale = 1;
    // Ellipsoid: centre a, semi-axes `axes`.
    Vec3 axes = Vec3::Ones();
    // Nail plate: the patch on the local -x side inside an ellipse of the
    // local y-z plane centred at (0, 0, patch_z) with semi-axes (patch_y,
    // patch_z_half), raised by `raise` over the capsule.
    double patch_z = 0, patch_y = 0, patch_z_half = 0, raise = 0;
    // World bounding sphere (for culling), set by finishPart.
    Vec3 bound_centre = Vec3::Zero();
    double bound_radius = 0;
  };
  struct PartShape {
    std::vector<Primitive> primitives;
    double blend = 2;  ///< smooth-union radius within the part, mm
    Vec3 bound_centre = Vec3::Zero();
    double bound_radius = 0;
  };
  struct Slab {
    std::array<Eigen::Vector2d, 4> outline;  // (y, z), counter-clockwise, already inset
    double centre_x_wrist = 0, centre_x_mcp = 0;
    double half_wrist = 0, half_mcp = 0;  // half thickness (inset)
    double z_wrist = 0, z_mcp = 1;
    double rounding = 0;
  };

  double primitiveValue(const Primitive& q, const Vec3& p) const;
  double slabValue(const Vec3& p) const;
  double partValue(int part, const Vec3& p) const;
  void finishPart(PartShape& s, double margin);

  HandPose pose_;
  std::array<Transform, kBodyCount> local_from_world_{};
  std::array<PartShape, kPartCount> parts_{};
  Slab slab_{};
  Primitive thenar_{};
  double web_blend_finger_ = 6, web_blend_thumb_ = 12;
  std::array<std::array<JointBlend, 3>, 5> joints_{};
  std::vector<Primitive> nails_;
  Vec3 lower_ = Vec3::Zero(), upper_ = Vec3::Zero();
};

}  // namespace handshape::mesh_detail
