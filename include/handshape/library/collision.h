#pragma once
// Collision geometry of a posed hand (docs/handshapes.md, "Validity rules").
//
// Every digit segment is a capsule around its bone axis, and the palm is the
// union of four metacarpal capsules. The paper chooses its convergence twists
// so that bent fingers just touch without colliding (§3.1); these capsules
// make that checkable for any handshape: each overlapping pair is reported
// with its depth. Radii come from the model's widths (P_i at the PIP, D_i at
// the DIP, docs/model.md) and, for the thumb and the fingertips, from the
// Sancho-Bru breadth/depth ratios (handshape-reference §3.3); every number is
// listed in docs/handshapes.md.
//
// Everything here is computed for the right hand in the palm frame (the pose
// of the default PoseOptions). A left hand is its mirror image, so every
// distance and depth is the same.

#include "handshape/controls/controls.h"
#include "handshape/core/math.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <span>
#include <string_view>
#include <vector>

namespace handshape {

/// The 19 capsules: 15 digit segments (thumb first, proximal to distal) and
/// the four metacarpals that make up the palm (index..pinky).
enum class Part : int {
  ThumbMetacarpal = 0,
  ThumbProximal,
  ThumbDistal,
  IndexProximal,
  IndexMiddle,
  IndexDistal,
  MiddleProximal,
  MiddleMiddle,
  MiddleDistal,
  RingProximal,
  RingMiddle,
  RingDistal,
  PinkyProximal,
  PinkyMiddle,
  PinkyDistal,
  PalmIndex,
  PalmMiddle,
  PalmRing,
  PalmPinky,
};
inline constexpr int kPartCount = 19;
constexpr std::size_t index(Part p) { return static_cast<std::size_t>(p); }
/// "thumb.metacarpal", "index.middle", "palm.ring", ...
std::string_view name(Part p);
/// The rigid body a part moves with (the four palm parts all move with the palm).
Body body(Part p);
/// The distal segment of a finger, and the three segments of a finger.
constexpr Part proximalPart(Finger f) { return static_cast<Part>(3 + 3 * static_cast<int>(f)); }
constexpr Part distalPart(Finger f) { return static_cast<Part>(5 + 3 * static_cast<int>(f)); }
constexpr Part palmPart(Finger f) { return static_cast<Part>(15 + static_cast<int>(f)); }

/// Capsule radii and the palm's metacarpal layout. Fractions of the model's
/// widths (P_i, D_i) or of hand breadth HB / hand length HL, so they scale
/// with the hand. Sources in docs/handshapes.md.
struct CapsuleSettings {
  /// Proximal phalanx radius = this × P_i (its width at the PIP).
  double proximal_radius_per_pip_width = 0.5;
  /// Middle phalanx radius = this × D_i (its width at the DIP).
  double middle_radius_per_dip_width = 0.5;
  /// Distal phalanx radius = this × D_i. Sancho-Bru: the distal phalanx's mean
  /// of breadth and depth is 0.84-0.87 of the middle phalanx's breadth.
  double distal_radius_per_dip_width = 0.43;
  /// Thumb radii, × HB: Sancho-Bru mean of breadth and depth, halved
  /// (proximal (0.231 + 0.227) / 4, distal (0.239 + 0.185) / 4). The
  /// metacarpal's is the shaft with its muscle cover, not the whole thenar.
  double thumb_metacarpal_radius_per_hb = 0.125;
  double thumb_proximal_radius_per_hb = 0.1145;
  double thumb_distal_radius_per_hb = 0.106;
  /// Palm: each metacarpal capsule runs from its CMC (on the palm plane,
  /// z = cmc_z × HL, y = cmc_y × HB; Buchholz/Sancho layout) to its finger's
  /// MCP, with radius = this × P_i.
  double palm_cmc_z_per_hl = 0.073;
  std::array<double, 4> palm_cmc_y_per_hb{0.126, 0.0, -0.129, -0.223};
  double palm_radius_per_pip_width = 0.5;
};

/// A capsule: the points within `radius` of the segment a-b. Palm frame, mm.
struct Capsule {
  Vec3 a = Vec3::Zero();  ///< proximal end of the axis
  Vec3 b = Vec3::Zero();  ///< distal end of the axis
  double radius = 0;
};

/// The posed capsules, indexed by Part. A distal segment's axis stops one
/// radius short of the tip landmark, so the capsule's surface reaches the
/// fingertip (the tip landmark is the end of the finger, docs/conventions.md, "Landmarks").
struct HandCapsules {
  std::array<Capsule, kPartCount> parts{};
  const Capsule& operator[](Part p) const { return parts[index(p)]; }
};

/// Each part's capsule radius (mm), indexed by Part: the one statement of
/// the radii, used by handCapsules and by the studio page's capsule drawing
/// (the WebAssembly model's `capsule_radii`, docs/studio.md).
std::array<double, kPartCount> partRadii(const HandModel& model,
                                         const CapsuleSettings& settings = {});

/// Capsules of a right-hand pose in the palm frame (default PoseOptions).
HandCapsules handCapsules(const HandModel& model, const HandPose& pose,
                          const CapsuleSettings& settings = {});
/// Convenience: controls → pose (right hand, palm frame) → capsules.
HandCapsules handCapsules(const HandModel& model, const HandshapeControls& controls,
                          const CapsuleSettings& settings = {});

/// Closest points between two segments p0-p1 and q0-q1 (Ericson, Real-Time
/// Collision Detection §5.1.9): s and t are the parameters along each.
struct ClosestPoints {
  Vec3 on_p = Vec3::Zero();
  Vec3 on_q = Vec3::Zero();
  double s = 0;
  double t = 0;
  double distance = 0;
};
ClosestPoints closestPoints(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// A pair of parts whose capsules are tested against each other.
struct PartPair {
  Part a;
  Part b;
};
/// Every pair that can collide: all pairs except parts of the same body and
/// parts of a parent and child body (they meet at their joint by design).
/// Fixed order: a < b, lexicographic.
std::span<const PartPair> collisionPairs();

/// Two capsules that overlap.
struct Collision {
  Part a;
  Part b;
  double depth_mm = 0;          ///< r_a + r_b − axis distance; > 0
  Vec3 point_a = Vec3::Zero();  ///< closest point on a's axis
  Vec3 point_b = Vec3::Zero();  ///< closest point on b's axis
};

/// Every overlapping pair among collisionPairs(), deepest first. Surfaces
/// that only touch (depth <= 0) are not listed.
std::vector<Collision> overlaps(const HandCapsules& capsules);

/// Signed surface gap of one pair: axis distance − r_a − r_b (negative =
/// overlap depth). Used by the contact solver as a smooth measure.
double surfaceGap(const HandCapsules& capsules, Part a, Part b);

}  // namespace handshape
