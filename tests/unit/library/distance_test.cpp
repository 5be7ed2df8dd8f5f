// Handshape distance (library/distance.h).
#include "handshape/library/distance.h"

#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <cmath>

namespace handshape {
namespace {

using testing::kLengthMm;

TEST(HandshapeDistance, IsZeroForOneHandshapeAndSymmetric) {
  const HandModel& model = HandModel::standard();
  HandshapeControls a, b;
  b.finger(Finger::Middle).bend = 40;
  EXPECT_DOUBLE_EQ(handshapeDistance(model, a, a).max_mm, 0.0);
  const HandshapeDistance ab = handshapeDistance(model, a, b), ba = handshapeDistance(model, b, a);
  EXPECT_DOUBLE_EQ(ab.mean_mm, ba.mean_mm);
  EXPECT_DOUBLE_EQ(ab.max_mm, ba.max_mm);
}

TEST(HandshapeDistance, SpreadingAStraightFingerMovesItsTipAlongACircle) {
  // A straight index rotates rigidly about its MCP, and the spread-tied twist
  // turns it about its own axis, so its tip moves by the chord 2 L sin(Δ/2).
  const HandModel& model = HandModel::standard();
  HandshapeControls a, b;
  b.finger(Finger::Index).spread = -10;
  const HandshapeDistance d = handshapeDistance(model, a, b);
  const double L = model.finger(Finger::Index).restingLength();
  EXPECT_EQ(d.farthest, Landmark::IndexTip);
  EXPECT_NEAR(d.max_mm, 2 * L * std::sin(toRadians(5.0)), kLengthMm);
  // Only the PIP, DIP and tip moved: the mean is their chords over 21.
  const FingerGeometry& g = model.finger(Finger::Index);
  const double chord = 2 * std::sin(toRadians(5.0));
  const double moved = chord * (g.proximal_length + (g.proximal_length + g.middle_length) + L);
  EXPECT_NEAR(d.mean_mm, moved / kLandmarkCount, kLengthMm);
}

TEST(HandshapeDistance, AThumbOnlyDifferenceIsSeenAtTheThumb) {
  const HandModel& model = HandModel::standard();
  HandshapeControls a, b;
  a.thumb = {30, 60, 10, 10};
  b.thumb = {30, 90, 10, 10};
  const HandshapeDistance d = handshapeDistance(model, a, b);
  EXPECT_EQ(d.farthest, Landmark::ThumbTip);
  // Four of 21 landmarks move: the mean is far below the maximum.
  EXPECT_LT(d.mean_mm, d.max_mm / 4);
}

}  // namespace
}  // namespace handshape
