#include "handshape/lexicon/handshape_metric.h"

#include "handshape/library/distance.h"
#include "handshape/model/hand_model.h"

namespace handshape {

double landmarkMeanDistanceMm(const HandshapeControls& a, const HandshapeControls& b) {
  return handshapeDistance(HandModel::standard(), a, b).mean_mm;
}

}  // namespace handshape
