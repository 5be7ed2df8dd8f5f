#pragma once
// How far apart two handshapes are: the one handshape distance of the
// project (docs/handshapes.md, "Distinct"; docs/architecture.md, "Where to
// change a rule"). The library's distinctness rule and report, the nearest
// handshape of `handshape fit` (fitting/nearest_handshape.h), the studio's
// nearest library handshape and the lexicon's search by handshape
// (lexicon/handshape_metric.h) all take it from here.
//
// Both shapes are posed as right hands in the palm frame, which aligns their
// palms (the palm is one rigid body, §3), and their landmarks are compared
// pairwise over a named landmark set. The mean is the overall difference (the
// millimetres the user sees); the maximum is the joint or tip that moved
// most, which is what tells minimal pairs such as A / S / T apart: they
// differ in the thumb alone, 3 landmarks of the 15 that move.

#include "handshape/controls/controls.h"
#include "handshape/core/math.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <span>

namespace handshape {

/// The landmark sets a handshape distance can be taken over.
enum class LandmarkSet {
  /// All 21 landmarks (model/digits.h order).
  All,
  /// The 15 landmarks the controls move: the thumb's MCP, IP and tip, each
  /// finger's PIP, DIP and tip. The 6 palm landmarks (wrist, thumb CMC, the
  /// finger MCPs) are the same in every shape with the palms aligned, so
  /// they would only dilute the mean (by 15/21).
  Moving,
};

/// The distance the user sees: every mean in mm that the library report,
/// `handshape fit`, the studio and the lexicon print.
inline constexpr LandmarkSet kHandshapeDistanceLandmarks = LandmarkSet::Moving;

/// The landmarks of a set, in model/digits.h order.
std::span<const Landmark> landmarksOf(LandmarkSet set);

/// The 21 landmarks of a shape posed as a right hand in the palm frame, mm
/// (controls clamped as when posing): what the distance compares, for callers
/// that compare one shape with many (fitting/nearest_handshape.h).
using PalmFrameLandmarks = std::array<Vec3, kLandmarkCount>;
PalmFrameLandmarks palmFrameLandmarks(const HandModel& model, const HandshapeControls& controls);

struct HandshapeDistance {
  double mean_mm = 0;                   ///< mean landmark distance over the set
  double max_mm = 0;                    ///< largest landmark distance in the set
  Landmark farthest = Landmark::Wrist;  ///< the landmark that moved most
};

/// Landmark distances between two posed shapes over `set`.
HandshapeDistance handshapeDistance(const PalmFrameLandmarks& a, const PalmFrameLandmarks& b,
                                    LandmarkSet set = kHandshapeDistanceLandmarks);

/// Landmark distances between two handshapes, palms aligned (right hand,
/// palm frame), over `set`. Controls are clamped as when posing.
HandshapeDistance handshapeDistance(const HandModel& model, const HandshapeControls& a,
                                    const HandshapeControls& b,
                                    LandmarkSet set = kHandshapeDistanceLandmarks);

/// Two library entries must differ by at least this much at their most-moved
/// landmark: half a fingertip's width (D_i ≈ 14-18 mm), a displacement a
/// signer sees at arm's length. Chosen in docs/handshapes.md.
inline constexpr double kDistinctMaxLandmarkMm = 8.0;

}  // namespace handshape
