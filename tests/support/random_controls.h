#pragma once
// Seeded random handshapes for tests and benchmarks: every control drawn
// uniformly over its range, optionally widened on both sides so that some
// controls fall beyond their limits (and get clamped).

#include "handshape/controls/controls.h"
#include "handshape/model/joint_limits.h"

#include <random>

namespace handshape::testing {

/// Controls drawn uniformly over each control's range widened by `beyond`
/// times its span on each side (0: within the limits; 0.25: about a third of
/// the values of each control lie outside). Works with any standard engine.
template <class RandomEngine>
HandshapeControls randomControls(RandomEngine& rng, const JointLimits& limits,
                                 double beyond = 0.0) {
  HandshapeControls c;
  for (int i = 0; i < kControlCount; ++i) {
    const auto id = static_cast<Control>(i);
    const RangeDeg r = controlRange(limits, id);
    std::uniform_real_distribution<double> u(r.min - beyond * r.span(), r.max + beyond * r.span());
    set(c, id, u(rng));
  }
  return c;
}

}  // namespace handshape::testing
