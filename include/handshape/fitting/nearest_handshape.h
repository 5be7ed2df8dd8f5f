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
#include "handshape/core/math.h"
#include "handshape/core/result.h"
#include "handshape/library/distance.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// A candidate handshape.
struct NamedHandshape {
  std::string name;
  HandshapeControls controls;
};

/// One ranked candidate.
struct HandshapeMatch {
  std::size_t index = 0;  ///< into the candidate list
  std::string name;
  double distance_mm = 0;  ///< handshapeDistance(...).mean_mm to the query (library/distance.h)
};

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
  std::vector<HandshapeMatch> nearest(const HandshapeControls& controls,
                                      std::size_t count = 1) const;
  std::size_t size() const { return names_.size(); }

 private:
  HandModel model_;
  std::vector<std::string> names_;
  std::vector<PalmFrameLandmarks> landmarks_;
};

}  // namespace handshape
