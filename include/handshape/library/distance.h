#pragma once
// How far apart two handshapes are (docs/handshapes.md, "Distinct").
//
// Both are posed as right hands in the palm frame, which aligns their palms
// (the palm is one rigid body, §3), and their 21 landmarks are compared
// pairwise. The mean is the overall difference; the maximum is the joint or
// tip that moved most, which is what tells minimal pairs such as A / S / T
// apart: they differ in the thumb alone, a few landmarks out of 21.

#include "handshape/controls/controls.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

namespace handshape {

struct HandshapeDistance {
  double mean_mm = 0;                   ///< mean landmark distance
  double max_mm = 0;                    ///< largest landmark distance
  Landmark farthest = Landmark::Wrist;  ///< the landmark that moved most
};

/// Landmark distances between two handshapes, palms aligned (right hand,
/// palm frame). Controls are clamped as when posing.
HandshapeDistance handshapeDistance(const HandModel& model, const HandshapeControls& a,
                                    const HandshapeControls& b);

/// Two library entries must differ by at least this much at their most-moved
/// landmark: half a fingertip's width (D_i ≈ 14-18 mm), a displacement a
/// signer sees at arm's length. Chosen in docs/handshapes.md.
inline constexpr double kDistinctMaxLandmarkMm = 8.0;

}  // namespace handshape
