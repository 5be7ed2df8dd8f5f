#pragma once
// Seeded random handshapes for property tests, shared by every test module.
#include "handshape/controls/controls.h"

#include <random>

namespace handshape::testing {

/// Uniform controls over each control's range, widened by `overshoot` × span
/// at both ends (0.2 = 20% beyond each limit, to exercise clamping).
inline HandshapeControls randomControls(std::mt19937& rng, const JointLimits& limits,
                                        double overshoot = 0.0) {
  std::uniform_real_distribution<double> u(-overshoot, 1.0 + overshoot);
  HandshapeControls c;
  for (int i = 0; i < kControlCount; ++i) {
    const RangeDeg r = controlRange(limits, static_cast<Control>(i));
    set(c, static_cast<Control>(i), r.min + u(rng) * r.span());
  }
  return c;
}

}  // namespace handshape::testing
