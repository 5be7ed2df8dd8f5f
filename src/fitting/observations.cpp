#include "handshape/fitting/observations.h"

#include <algorithm>
#include <utility>

namespace handshape {

std::vector<ObservedLandmarks> observedLandmarks(const LandmarkSequence& sequence, bool with_arm) {
  const double to_mm = sequence.units == LandmarkUnits::WorldMetres ? 1000.0 : 1.0;
  std::vector<ObservedLandmarks> out;
  out.reserve(sequence.frames.size());
  for (const LandmarkFrame& f : sequence.frames) {
    ObservedLandmarks o;
    for (std::size_t i = 0; i < kLandmarkCount; ++i) {
      o.weights[i] = f.present[i] ? std::clamp(f.confidence[i], 0.0, 1.0) : 0.0;
      o.positions_mm[i] = f.present[i] ? Vec3(to_mm * f.points[i]) : Vec3::Zero();
    }
    if (with_arm && f.arm && f.arm->any()) {
      ObservedArm arm;
      for (const auto& [from, to] :
           {std::pair<const ArmPoint*, ObservedArmPoint*>{&f.arm->elbow, &arm.elbow},
            {&f.arm->shoulder, &arm.shoulder},
            {&f.arm->other_shoulder, &arm.other_shoulder}}) {
        if (!from->present()) continue;
        to->position_mm = to_mm * from->position;
        to->weight = std::clamp(from->confidence, 0.0, 1.0);
      }
      o.arm = arm;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace handshape
