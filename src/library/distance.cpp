// Handshape distance: landmarks compared with the palms aligned.

#include "handshape/library/distance.h"

#include "handshape/kinematics/forward_kinematics.h"

namespace handshape {
namespace {

constexpr std::array<Landmark, kLandmarkCount> allLandmarks() {
  std::array<Landmark, kLandmarkCount> out{};
  for (int i = 0; i < kLandmarkCount; ++i)
    out[static_cast<std::size_t>(i)] = static_cast<Landmark>(i);
  return out;
}
constexpr std::array<Landmark, kLandmarkCount> kAllLandmarks = allLandmarks();

constexpr std::array<Landmark, 15> kMovingLandmarks = {
    Landmark::ThumbMcp,  Landmark::ThumbIp,  Landmark::ThumbTip,  Landmark::IndexPip,
    Landmark::IndexDip,  Landmark::IndexTip, Landmark::MiddlePip, Landmark::MiddleDip,
    Landmark::MiddleTip, Landmark::RingPip,  Landmark::RingDip,   Landmark::RingTip,
    Landmark::PinkyPip,  Landmark::PinkyDip, Landmark::PinkyTip,
};

}  // namespace

std::span<const Landmark> landmarksOf(LandmarkSet set) {
  if (set == LandmarkSet::All) return kAllLandmarks;
  return kMovingLandmarks;
}

PalmFrameLandmarks palmFrameLandmarks(const HandModel& model, const HandshapeControls& controls) {
  // The default PoseOptions put every hand in the same palm frame: aligning
  // the palms is the identity.
  HandPose pose;
  poseFromControls(model, controls, pose);
  return pose.landmarks;
}

HandshapeDistance handshapeDistance(const PalmFrameLandmarks& a, const PalmFrameLandmarks& b,
                                    LandmarkSet set) {
  const std::span<const Landmark> landmarks = landmarksOf(set);
  HandshapeDistance d;
  double sum = 0;
  for (Landmark l : landmarks) {
    const double dist = (a[index(l)] - b[index(l)]).norm();
    sum += dist;
    if (dist > d.max_mm) {
      d.max_mm = dist;
      d.farthest = l;
    }
  }
  d.mean_mm = sum / static_cast<double>(landmarks.size());
  return d;
}

HandshapeDistance handshapeDistance(const HandModel& model, const HandshapeControls& a,
                                    const HandshapeControls& b, LandmarkSet set) {
  return handshapeDistance(palmFrameLandmarks(model, a), palmFrameLandmarks(model, b), set);
}

}  // namespace handshape
