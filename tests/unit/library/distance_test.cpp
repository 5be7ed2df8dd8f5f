// Handshape distance (library/distance.h).
#include "handshape/library/distance.h"

#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <algorithm>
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
  // Only the PIP, DIP and tip moved: the mean is their chords over the 15
  // moving landmarks (the distance the user sees), or over all 21.
  const FingerGeometry& g = model.finger(Finger::Index);
  const double chord = 2 * std::sin(toRadians(5.0));
  const double moved = chord * (g.proximal_length + (g.proximal_length + g.middle_length) + L);
  EXPECT_NEAR(d.mean_mm, moved / 15, kLengthMm);
  EXPECT_NEAR(handshapeDistance(model, a, b, LandmarkSet::All).mean_mm, moved / kLandmarkCount,
              kLengthMm);
}

TEST(HandshapeDistance, AThumbOnlyDifferenceIsSeenAtTheThumb) {
  const HandModel& model = HandModel::standard();
  HandshapeControls a, b;
  a.thumb = {30, 60, 10, 10};
  b.thumb = {30, 90, 10, 10};
  const HandshapeDistance d = handshapeDistance(model, a, b);
  EXPECT_EQ(d.farthest, Landmark::ThumbTip);
  // Three of the 15 moving landmarks move: the mean is far below the maximum.
  EXPECT_LT(d.mean_mm, d.max_mm / 4);
}

TEST(HandshapeDistance, TheMovingLandmarksAreThoseTheControlsMove) {
  // Every landmark outside LandmarkSet::Moving stays put for any controls, so
  // the largest distance is the same over either set.
  const HandModel& model = HandModel::standard();
  const std::span<const Landmark> moving = landmarksOf(LandmarkSet::Moving);
  ASSERT_EQ(moving.size(), 15u);
  ASSERT_EQ(landmarksOf(LandmarkSet::All).size(), static_cast<std::size_t>(kLandmarkCount));
  HandshapeControls a, b;
  b.thumb = {80, 100, 40, 60};
  for (FingerControls& f : b.fingers) f = {20, 150, 90};
  const PalmFrameLandmarks pa = palmFrameLandmarks(model, a), pb = palmFrameLandmarks(model, b);
  for (int i = 0; i < kLandmarkCount; ++i) {
    const auto l = static_cast<Landmark>(i);
    const bool listed = std::find(moving.begin(), moving.end(), l) != moving.end();
    const double moved = (pa[index(l)] - pb[index(l)]).norm();
    if (listed) {
      EXPECT_GT(moved, 1.0) << kLandmarkNames[index(l)];
    } else {
      EXPECT_EQ(moved, 0.0) << kLandmarkNames[index(l)];
    }
  }
  EXPECT_EQ(handshapeDistance(pa, pb, LandmarkSet::All).max_mm,
            handshapeDistance(pa, pb, LandmarkSet::Moving).max_mm);
}

}  // namespace
}  // namespace handshape
