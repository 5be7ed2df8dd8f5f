#pragma once
// The nearest named handshape to a fitted one (docs/fitting.md, "Nearest
// handshape"). The candidates are any list of named controls (the handshape
// library's entries, a user's own set), so this module does not depend on
// where they come from.
//
// Distance: the handshape distance (library/distance.h) over the landmarks
// the controls move (LandmarkSet::Moving): both handshapes posed on the same
// model, right hand, in the palm frame, which aligns their palms exactly; the
// mean, over the thumb's MCP, IP and tip and each finger's PIP, DIP and tip,
// of the distance between corresponding landmarks, in mm. The palm landmarks
// (wrist, thumb CMC, MCPs) never move, so they would only dilute the mean.
// Orientation and position of the hand are not part of a handshape and do not
// enter. On the standard model it is the mean the studio and the lexicon show.

#include "handshape/controls/controls.h"
#include "handshape/controls/orientation.h"
#include "handshape/core/math.h"
#include "handshape/core/result.h"
#include "handshape/library/distance.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace handshape {

/// A candidate handshape.
struct NamedHandshape {
  NamedHandshape() = default;
  NamedHandshape(std::string name_, const HandshapeControls& controls_)
      : name(std::move(name_)), controls(controls_) {}

  std::string name;
  HandshapeControls controls;
  /// The orientation that tells this candidate from another with the same
  /// controls (H = U turned, for a right hand; docs/handshapes.md), or
  /// nullopt: the citation orientation when it shares its controls with an
  /// oriented candidate (U, K, G), else no orientation at all.
  std::optional<HandOrientation> orientation{};
  /// Ranked only against frames with an orientation (H, P, Q: without one
  /// they are their partners U, K, G under another name).
  bool needs_orientation = false;
};

/// One ranked candidate.
struct HandshapeMatch {
  std::size_t index = 0;  ///< into the candidate list
  std::string name;
  double distance_mm = 0;  ///< handshapeDistance(...).mean_mm to the query (library/distance.h)
  /// With an orientation given and a candidate that shares its controls with
  /// an oriented one: orientationDistanceDeg between the frame's orientation
  /// and the candidate's, degrees.
  std::optional<double> orientation_deg{};
};

/// The angle of the rotation between two hand orientations (their
/// signerFromPalm rotations), degrees in [0, 180]: 0 for the same fingers
/// and palm directions, 180 between U (fingers up, palm forward) and H
/// (fingers left, palm back).
double orientationAngleDeg(const HandOrientation& a, const HandOrientation& b);

/// How far apart two orientations are for telling H from U, degrees: the
/// angle between their finger directions plus `kPalmWeight` times the angle
/// between their palm directions. The letters that an orientation tells
/// apart differ by where the fingers point (H left, P down-forward, Q
/// forward, against U's, K's and G's up: 90° or more; docs/handshapes.md),
/// while the palm's facing varies between signers (a U shown with the palm
/// toward the signer is still a U). A quarter keeps the palm's share (at
/// most 45°) below those 90°, so the palm only decides between fingers
/// about equally far from both. With the whole rotation
/// (orientationAngleDeg), or a palm weighing half, such a U is as near or
/// nearer to H, whose palm faces back. docs/fitting.md, "Nearest handshape".
inline constexpr double kPalmWeight = 0.25;
double orientationDistanceDeg(const HandOrientation& a, const HandOrientation& b);

/// Reads a list of named handshapes: either a JSON array of "handshape/1"
/// objects or an object whose "handshapes" member is one. Each needs a
/// non-empty, unique "name". Errors name the entry ("handshapes[3]: ...").
Result<std::vector<NamedHandshape>> parseNamedHandshapes(std::string_view text);

/// The distance above between two handshapes, mm (symmetric, 0 for equal
/// controls, controls clamped to their ranges as when posed).
double meanMovingLandmarkDistance(const HandModel& model, const HandshapeControls& a,
                                  const HandshapeControls& b);

/// Ranks a fixed list of candidates by the handshape distance
/// (handshapeDistance over kHandshapeDistanceLandmarks). The candidates'
/// landmarks are computed once, at construction.
class HandshapeMatcher {
 public:
  HandshapeMatcher(const HandModel& model, std::span<const NamedHandshape> candidates);

  /// The `count` nearest candidates, nearest first (fewer if the list is
  /// shorter). Ties keep the candidates' order.
  /// Candidates with needs_orientation are left out, so this is the ranking
  /// of the candidates without them.
  std::vector<HandshapeMatch> nearest(const HandshapeControls& controls,
                                      std::size_t count = 1) const;
  /// The same ranking for a frame whose orientation in the signer's space is
  /// known (fitting/arm.h), of a `side` hand: candidates with equal controls
  /// of which at least one has an orientation (U and H, K and P, G and Q)
  /// form a group, and only the member whose orientation is nearest to the
  /// frame's (orientationDistanceDeg; a member without one counts as the
  /// citation orientation; a left hand compares with the mirrored
  /// orientations) is ranked, at the group's distance. Every other
  /// candidate is ranked as by nearest(). docs/fitting.md, "Nearest handshape".
  std::vector<HandshapeMatch> nearest(const HandshapeControls& controls, std::size_t count,
                                      const HandOrientation& orientation, Side side) const;
  std::size_t size() const { return names_.size(); }

 private:
  HandModel model_;
  std::vector<HandshapeMatch> rank(const HandshapeControls& controls, std::size_t count,
                                   const HandOrientation* orientation, Side side) const;

  std::vector<std::string> names_;
  std::vector<PalmFrameLandmarks> landmarks_;
  std::vector<bool> needs_orientation_;
  /// Per candidate: its group's id (the index of its first member) when it
  /// shares its controls with an oriented candidate, else its own index.
  std::vector<std::size_t> group_;
  /// Per candidate: its orientation, the citation one when unset.
  std::vector<HandOrientation> orientations_;
  std::vector<bool> grouped_;
};

}  // namespace handshape
