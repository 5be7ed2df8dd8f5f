#pragma once
// What the fitter observes, from the landmark readers' frames (docs/fitting.md,
// "Landmark conventions"): one rule for `handshape fit` and the tests.

#include "handshape/fitting/fitter.h"
#include "handshape/formats/landmarks.h"

#include <vector>

namespace handshape {

/// Each frame of `sequence` in millimetres (world metres × 1000; other units
/// as they are), a present point weighing its confidence clamped to [0, 1],
/// a missing one 0. With `with_arm`, a frame's present arm points (elbow,
/// shoulders) are passed on the same way, so the fit also reads the wrist
/// (fitting/arm.h); without, the frames carry no arm.
std::vector<ObservedLandmarks> observedLandmarks(const LandmarkSequence& sequence,
                                                 bool with_arm = true);

}  // namespace handshape
