#include "handshape/lexicon/handshape_metric.h"

#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

namespace handshape {

double landmarkMeanDistanceMm(const HandshapeControls& a, const HandshapeControls& b) {
  const HandModel& model = HandModel::standard();
  HandPose pa;
  HandPose pb;
  poseFromControls(model, a, pa);
  poseFromControls(model, b, pb);
  double sum = 0;
  for (int i = 0; i < kLandmarkCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    sum += (pa.landmarks[k] - pb.landmarks[k]).norm();
  }
  return sum / kLandmarkCount;
}

}  // namespace handshape
