// Handshape distance: landmarks compared with the palms aligned.

#include "handshape/library/distance.h"

#include "handshape/kinematics/forward_kinematics.h"

namespace handshape {

HandshapeDistance handshapeDistance(const HandModel& model, const HandshapeControls& a,
                                    const HandshapeControls& b) {
  // The default PoseOptions put both hands in the same palm frame: aligning
  // the palms is the identity.
  HandPose pa, pb;
  poseFromControls(model, a, pa);
  poseFromControls(model, b, pb);
  HandshapeDistance d;
  double sum = 0;
  for (int i = 0; i < kLandmarkCount; ++i) {
    const double dist =
        (pa.landmarks[static_cast<std::size_t>(i)] - pb.landmarks[static_cast<std::size_t>(i)])
            .norm();
    sum += dist;
    if (dist > d.max_mm) {
      d.max_mm = dist;
      d.farthest = static_cast<Landmark>(i);
    }
  }
  d.mean_mm = sum / kLandmarkCount;
  return d;
}

}  // namespace handshape
