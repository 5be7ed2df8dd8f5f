#pragma once
// The distance the lexicon uses for "signs with this handshape".
//
// An interface so that another distance can replace the default without
// touching the lexicon. The default is the handshape distance
// (library/distance.h) on the standard model: both handshapes posed as right
// hands in the palm frame (which aligns the palms: the palm is one rigid body,
// §3), the mean distance of the 15 landmarks the controls move, in
// millimetres; the same figure the studio and `handshape fit` show for the
// pair. A left-hand transcription of a shape then finds the same signs as the
// right-hand one.

#include "handshape/controls/controls.h"

#include <functional>

namespace handshape {

/// A distance between two handshapes: >= 0, 0 for equal shapes, symmetric.
using HandshapeMetric = std::function<double(const HandshapeControls&, const HandshapeControls&)>;

/// handshapeDistance(HandModel::standard(), a, b).mean_mm (library/distance.h):
/// the mean distance in mm of the moving landmarks, palms aligned (controls
/// clamped as when posing).
double landmarkMeanDistanceMm(const HandshapeControls& a, const HandshapeControls& b);

}  // namespace handshape
