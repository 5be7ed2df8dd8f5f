#pragma once
// Contacts a handshape requires: "D: the thumb tip touches the middle
// fingertip", "A: the thumb pad lies against the radial side of the index".
//
// A contact site is a stretch of one capsule's surface (collision.h): the part,
// a range along its axis (0 = proximal joint, 1 = distal end of the axis) and
// the surface that must face the other site:
//
//   pad     the palmar (flexion) side, the body frame's +x
//   back    the dorsal (nail) side, -x
//   radial  toward the thumb side: +y for fingers and the palm; for the thumb
//           the side that faces away from the palm when it is opposed, -y
//   ulnar   the opposite side
//   tip     a fingertip: the distal segment from 0.6 to 1, facing between the
//           apex and the pad (+z and +x, 45 degrees each)
//   any     no side
//
// Text form: "<part>[.<surface>]" or "<digit>.tip", e.g. "thumb.tip",
// "index.proximal.radial", "palm.ring.pad" (the ring metacarpal, palmar side).
// A contact holds when the surface gap between the two stretches is within its
// range (default: from -touch tolerance to +max gap, i.e. touching within a
// millimetre, allowing the soft tissue to yield a little) and, for named
// surfaces, the line between the closest axis points leaves each site within
// the surface's cone. Numbers and reasons in docs/handshapes.md.

#include "handshape/core/result.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/collision.h"

#include <optional>
#include <string>
#include <string_view>

namespace handshape {

enum class Surface { Any, Pad, Back, Radial, Ulnar, Tip };
std::string_view name(Surface s);

/// A stretch of one part's surface.
struct ContactSite {
  Part part = Part::ThumbDistal;
  Surface surface = Surface::Any;
  double from = 0;  ///< start along the capsule axis, [0, 1]
  double to = 1;    ///< end along the capsule axis, [from, 1]
  bool operator==(const ContactSite&) const = default;
};

/// Parses "thumb.tip", "index.proximal.radial", "palm.ring.pad", ... (the
/// default range of the surface). Errors name the unknown word.
Result<ContactSite> parseContactSite(std::string_view text);
/// The default range for a surface on a part (tip: 0.6..1, else 0..1).
ContactSite defaultSite(Part part, Surface surface);
/// The text form, without the range.
std::string siteName(const ContactSite& site);

/// Tolerances of contact checks, mm and degrees (docs/handshapes.md).
struct ContactSettings {
  /// Overlap two touching surfaces may show: skin and pulp yield about a
  /// millimetre under light contact; the same number bounds collisions.
  double touch_tolerance_mm = 1.5;
  /// Largest gap that still counts as touching.
  double max_touch_gap_mm = 1.0;
  /// Largest angle between the contact line and a named surface's normal.
  double surface_cone_deg = 75.0;
};

/// A required contact between two sites. The gap range defaults to
/// [-touch_tolerance, max_touch_gap]; an entry may widen it (with a reason)
/// or use it for a required separation ("C: thumb 15-40 mm from the index").
struct Contact {
  ContactSite a;
  ContactSite b;
  std::optional<double> min_gap_mm;
  std::optional<double> max_gap_mm;
  std::string note;  ///< why the range differs from the default, if it does
  double minGap(const ContactSettings& s) const {
    return min_gap_mm.value_or(-s.touch_tolerance_mm);
  }
  double maxGap(const ContactSettings& s) const { return max_gap_mm.value_or(s.max_touch_gap_mm); }
};

/// What a contact measures on a pose.
struct ContactMeasure {
  double gap_mm = 0;            ///< surface gap between the two stretches (< 0: overlap)
  double angle_a_deg = 0;       ///< contact line vs a's surface normal (0 for Any)
  double angle_b_deg = 0;       ///< contact line vs b's surface normal
  Vec3 point_a = Vec3::Zero();  ///< closest point on a's axis
  Vec3 point_b = Vec3::Zero();
  bool gap_ok = false;
  bool surfaces_ok = false;
  bool holds() const { return gap_ok && surfaces_ok; }
};

/// The outward normal of a surface at a part, in the palm frame (zero for Any).
Vec3 surfaceNormal(const HandPose& pose, Part part, Surface surface);

/// Measures one contact on a right-hand pose and its capsules.
ContactMeasure measureContact(const HandPose& pose, const HandCapsules& capsules,
                              const Contact& contact, const ContactSettings& settings = {});

}  // namespace handshape
