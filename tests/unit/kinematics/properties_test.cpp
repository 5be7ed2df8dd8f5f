// Property tests over many random controls, in and beyond range: rigid
// segments keep their lengths, frames stay orthonormal, nothing is NaN.
#include "handshape/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include "support/random_controls.h"
#include "support/tolerances.h"
#include <cmath>
#include <random>

namespace handshape {
namespace {

using testing::kLengthMm;
using testing::kOrthonormality;

constexpr int kRandomPoses = 3000;

// Each control drawn over its range widened by this fraction of its span on
// each side, so that clamping is exercised too.
constexpr double kBeyondLimits = 0.2;

TEST(KinematicsProperties, RandomPosesPreserveSegmentsFramesAndFiniteness) {
  const HandModel& m = HandModel::standard();
  std::mt19937 rng(20261213);
  for (int n = 0; n < kRandomPoses; ++n) {
    const HandshapeControls c = testing::randomControls(rng, m.limits(), kBeyondLimits);
    HandPose p;
    poseFromControls(m, c, p);
    for (const Transform& t : p.bodies) {
      ASSERT_TRUE(t.rotation.allFinite() && t.translation.allFinite());
      EXPECT_LT((t.rotation.transpose() * t.rotation - Mat3::Identity()).norm(), kOrthonormality);
      EXPECT_NEAR(t.rotation.determinant(), 1.0, kOrthonormality);
    }
    for (const Vec3& l : p.landmarks) ASSERT_TRUE(l.allFinite());
    // Each body's origin is its proximal landmark, and each child sits at the
    // end of its parent along the parent's z.
    for (Finger f : kFingers) {
      const FingerGeometry& g = m.finger(f);
      const std::size_t l = index(mcpLandmark(f));
      const double lengths[] = {g.proximal_length, g.middle_length, g.distal_length};
      for (std::size_t s = 0; s < 3; ++s) {
        EXPECT_NEAR((p.landmarks[l + s + 1] - p.landmarks[l + s]).norm(), lengths[s], kLengthMm);
        const Transform& body = p.bodies[index(proximalBody(f)) + s];
        EXPECT_LT((body.translation - p.landmarks[l + s]).norm(), kLengthMm);
        EXPECT_LT((body.apply(Vec3(0, 0, lengths[s])) - p.landmarks[l + s + 1]).norm(), kLengthMm);
      }
    }
    const ThumbGeometry& t = m.thumb();
    const double lengths[] = {t.metacarpal_length, t.proximal_length, t.distal_length};
    for (std::size_t s = 0; s < 3; ++s)
      EXPECT_NEAR((p.landmarks[index(Landmark::ThumbCmc) + s + 1] -
                   p.landmarks[index(Landmark::ThumbCmc) + s])
                      .norm(),
                  lengths[s], kLengthMm);
    if (::testing::Test::HasFailure()) break;  // one failing pose tells enough
  }
}

TEST(KinematicsProperties, ClampedControlsPoseLikeTheirBounds) {
  const HandModel& m = HandModel::standard();
  std::mt19937 rng(5);
  for (int n = 0; n < 500; ++n) {
    const HandshapeControls c = testing::randomControls(rng, m.limits(), kBeyondLimits);
    HandshapeControls bounded = c;
    for (int i = 0; i < kControlCount; ++i) {
      const auto id = static_cast<Control>(i);
      set(bounded, id, controlRange(m.limits(), id).clamp(get(c, id)));
    }
    HandPose a, b;
    poseFromControls(m, c, a);
    poseFromControls(m, bounded, b);
    for (std::size_t l = 0; l < kLandmarkCount; ++l) ASSERT_EQ(a.landmarks[l], b.landmarks[l]);
  }
}

}  // namespace
}  // namespace handshape
