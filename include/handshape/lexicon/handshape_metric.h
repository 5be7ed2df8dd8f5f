#pragma once
// The distance the lexicon uses for "signs with this handshape".
//
// An interface so the handshape library's distance can replace the default
// without touching the lexicon. The default poses both handshapes as right
// hands in the palm frame (which aligns the palms: the palm is one rigid body,
// §3) with the standard model and takes the mean distance of their 21
// landmarks, in millimetres. A left-hand transcription of a shape then finds
// the same signs as the right-hand one.

#include "handshape/controls/controls.h"

#include <functional>

namespace handshape {

/// A distance between two handshapes: >= 0, 0 for equal shapes, symmetric.
using HandshapeMetric = std::function<double(const HandshapeControls&, const HandshapeControls&)>;

/// Mean landmark distance in mm between the two shapes posed as right hands
/// of HandModel::standard() (controls clamped as when posing).
double landmarkMeanDistanceMm(const HandshapeControls& a, const HandshapeControls& b);

}  // namespace handshape
