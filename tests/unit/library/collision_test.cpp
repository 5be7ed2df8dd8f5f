// Capsules of the posed hand and their overlaps (library/collision.h).
#include "handshape/library/collision.h"

#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <algorithm>
#include <cmath>

namespace handshape {
namespace {

using testing::kLengthMm;

TEST(ClosestPoints, ParallelSegmentsAreTheirSeparationApart) {
  const ClosestPoints cp = closestPoints({0, 0, 0}, {0, 0, 10}, {3, 4, 2}, {3, 4, 8});
  EXPECT_NEAR(cp.distance, 5.0, kLengthMm);
}

TEST(ClosestPoints, CrossingSegmentsMeetAtTheirCrossing) {
  // Two segments crossing at (1, 0, 0), 2 mm apart along z.
  const ClosestPoints cp = closestPoints({0, 0, 0}, {2, 0, 0}, {1, -1, 2}, {1, 1, 2});
  EXPECT_NEAR(cp.distance, 2.0, kLengthMm);
  EXPECT_NEAR(cp.s, 0.5, 1e-12);
  EXPECT_NEAR(cp.t, 0.5, 1e-12);
}

TEST(ClosestPoints, BeyondTheEndsTheEndpointsAreClosest) {
  // Collinear, with a 3 mm gap between the end of one and the start of the other.
  const ClosestPoints cp = closestPoints({0, 0, 0}, {0, 0, 5}, {0, 0, 8}, {0, 0, 12});
  EXPECT_NEAR(cp.distance, 3.0, kLengthMm);
  EXPECT_NEAR(cp.s, 1.0, 1e-12);
  EXPECT_NEAR(cp.t, 0.0, 1e-12);
}

TEST(ClosestPoints, APointAgainstASegment) {
  const ClosestPoints cp = closestPoints({0, 3, 4}, {0, 3, 4}, {-5, 0, 0}, {5, 0, 0});
  EXPECT_NEAR(cp.distance, 5.0, kLengthMm);
  EXPECT_NEAR(cp.t, 0.5, 1e-12);
}

TEST(HandCapsules, RadiiComeFromTheModelWidthsAndTipsEndAtTheTipLandmark) {
  const HandModel& model = HandModel::standard();
  HandPose pose;
  poseFromControls(model, HandshapeControls{}, pose);
  const CapsuleSettings s;
  const HandCapsules c = handCapsules(model, pose, s);
  for (Finger f : kFingers) {
    const FingerGeometry& g = model.finger(f);
    EXPECT_DOUBLE_EQ(c[proximalPart(f)].radius, 0.5 * g.width_pip);
    EXPECT_DOUBLE_EQ(c[distalPart(f)].radius, s.distal_radius_per_dip_width * g.width_dip);
    // The distal capsule's surface reaches the tip landmark: axis end + radius.
    const Capsule& d = c[distalPart(f)];
    const Vec3 tip = pose.landmarks[index(mcpLandmark(f)) + 3];
    EXPECT_NEAR((d.b - tip).norm(), d.radius, kLengthMm);
    EXPECT_NEAR((c[palmPart(f)].b - g.mcp_position).norm(), 0.0, kLengthMm);
  }
  EXPECT_DOUBLE_EQ(c[Part::ThumbDistal].radius, s.thumb_distal_radius_per_hb * model.handBreadth());
}

// partRadii is the one statement of the radii: the posed capsules have them,
// for a hand of another size too.
TEST(HandCapsules, TheirRadiiArePartRadii) {
  HandModelSettings small;
  small.hand_length_mm = 170;
  small.hand_breadth_mm = 75;
  for (const HandModel& model : {HandModel::standard(), HandModel::create(small).value()}) {
    HandPose pose;
    poseFromControls(model, HandshapeControls{}, pose);
    const HandCapsules c = handCapsules(model, pose);
    const std::array<double, kPartCount> r = partRadii(model);
    for (int p = 0; p < kPartCount; ++p)
      EXPECT_EQ(c.parts[static_cast<std::size_t>(p)].radius, r[static_cast<std::size_t>(p)])
          << name(static_cast<Part>(p));
  }
}

TEST(CollisionPairs, LeaveOutPartsOfOneBodyAndPartsJoinedAtAJoint) {
  auto listed = [](Part a, Part b) {
    const auto pairs = collisionPairs();
    return std::any_of(pairs.begin(), pairs.end(), [&](const PartPair& p) {
      return (p.a == a && p.b == b) || (p.a == b && p.b == a);
    });
  };
  EXPECT_FALSE(listed(Part::IndexProximal, Part::IndexMiddle));  // the PIP joint
  EXPECT_FALSE(listed(Part::PalmIndex, Part::PalmMiddle));       // both the palm
  EXPECT_FALSE(listed(Part::IndexProximal, Part::PalmMiddle));   // MCP joins it to the palm
  EXPECT_FALSE(listed(Part::ThumbMetacarpal, Part::PalmIndex));  // the CMC joint
  EXPECT_TRUE(listed(Part::IndexProximal, Part::IndexDistal));   // a finger folding on itself
  EXPECT_TRUE(listed(Part::IndexDistal, Part::PalmMiddle));      // a fingertip in the palm
  EXPECT_TRUE(listed(Part::ThumbDistal, Part::IndexMiddle));
  EXPECT_TRUE(listed(Part::IndexMiddle, Part::MiddleMiddle));
}

TEST(Overlaps, ReportsTheDepthOfEveryOverlappingPairDeepestFirst) {
  HandCapsules c;
  // Park every capsule far apart, then place three that overlap.
  for (int i = 0; i < kPartCount; ++i) {
    const double x = 1000.0 + 100.0 * i;
    c.parts[static_cast<std::size_t>(i)] = {{x, 0, 0}, {x, 0, 10}, 1.0};
  }
  c.parts[index(Part::IndexDistal)] = {{0, 0, 0}, {0, 0, 10}, 6.0};
  c.parts[index(Part::MiddleDistal)] = {{10, 0, 0}, {10, 0, 10}, 6.0};  // 2 mm deep
  c.parts[index(Part::RingDistal)] = {{0, 7, 0}, {0, 7, 10}, 4.0};      // 3 mm into the index
  const std::vector<Collision> found = overlaps(c);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].a, Part::IndexDistal);
  EXPECT_EQ(found[0].b, Part::RingDistal);
  EXPECT_NEAR(found[0].depth_mm, 3.0, kLengthMm);
  EXPECT_EQ(found[1].b, Part::MiddleDistal);
  EXPECT_NEAR(found[1].depth_mm, 2.0, kLengthMm);
  EXPECT_NEAR(surfaceGap(c, Part::IndexDistal, Part::MiddleDistal), -2.0, kLengthMm);
}

TEST(Overlaps, TheNeutralHandPutsTheThumbInsideTheIndex) {
  // Failing example from the model itself: at the neutral controls the thumb
  // lies in the palm plane 5 mm from the index metacarpal (model-spec §3.2).
  const HandCapsules c = handCapsules(HandModel::standard(), HandshapeControls{});
  const std::vector<Collision> found = overlaps(c);
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found.front().a, Part::ThumbProximal);
  EXPECT_GT(found.front().depth_mm, 5.0);
}

TEST(Overlaps, ASpreadHandWithTheThumbOutHasNone) {
  HandshapeControls open;
  open.thumb = {80, 0, 0, 0};
  open.finger(Finger::Index).spread = -10;
  open.finger(Finger::Ring).spread = 10;
  open.finger(Finger::Pinky).spread = 15;
  EXPECT_TRUE(overlaps(handCapsules(HandModel::standard(), open)).empty());
}

}  // namespace
}  // namespace handshape
