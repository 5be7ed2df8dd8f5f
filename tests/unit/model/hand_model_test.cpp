// Tests of the model's geometry against model-spec §3 and the paper §3.1.
#include "handshape/model/hand_model.h"

#include "handshape/core/math.h"

#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <cmath>

namespace handshape {
namespace {

using testing::kLengthMm;

// The spec's table of default segment lengths and widths (model-spec §3),
// rounded to 0.1 mm there.
constexpr double kSpecRoundingMm = 0.05 + 1e-9;

TEST(HandModel, DefaultHandHasTheSpecDimensions) {
  const HandModel& m = HandModel::standard();
  EXPECT_DOUBLE_EQ(m.handLength(), 190.0);
  EXPECT_DOUBLE_EQ(m.handBreadth(), 84.0);
  const double proximal[] = {46.6, 50.5, 46.4, 38.8};
  const double middle[] = {27.2, 32.3, 31.4, 22.2};
  const double distal[] = {18.4, 20.5, 20.3, 17.7};
  const double pip_width[] = {19.4, 17.8, 17.0, 15.6};
  const double dip_width[] = {17.6, 17.3, 16.1, 14.4};
  for (Finger f : kFingers) {
    const FingerGeometry& g = m.finger(f);
    const std::size_t i = index(f);
    SCOPED_TRACE(std::string(name(f)));
    EXPECT_NEAR(g.proximal_length, proximal[i], kSpecRoundingMm);
    EXPECT_NEAR(g.middle_length, middle[i], kSpecRoundingMm);
    EXPECT_NEAR(g.distal_length, distal[i], kSpecRoundingMm);
    EXPECT_NEAR(g.width_pip, pip_width[i], kSpecRoundingMm);
    EXPECT_NEAR(g.width_dip, dip_width[i], kSpecRoundingMm);
  }
  EXPECT_NEAR(m.thumb().metacarpal_length, 47.7, kSpecRoundingMm);
  EXPECT_NEAR(m.thumb().proximal_length, 37.2, kSpecRoundingMm);
  EXPECT_NEAR(m.thumb().distal_length, 30.0, kSpecRoundingMm);
  EXPECT_NEAR(m.mcpSpacing(0), 21.0, kSpecRoundingMm);
  EXPECT_NEAR(m.mcpSpacing(1), 17.0, kSpecRoundingMm);
  EXPECT_NEAR(m.mcpSpacing(2), 17.0, kSpecRoundingMm);
}

// §3.1: q_2, q_4, q_5 from the paper's formulas (q_4 with B_3, the ring
// finger's gap to the middle finger; model-spec §3.1), q_3 = 0. The test
// recomputes them from the geometry the model exposes.
TEST(HandModel, ConvergenceTwistsFollowThePaperFormulas) {
  const HandModel& m = HandModel::standard();
  const FingerGeometry& index = m.finger(Finger::Index);
  const FingerGeometry& middle = m.finger(Finger::Middle);
  const FingerGeometry& ring = m.finger(Finger::Ring);
  const FingerGeometry& pinky = m.finger(Finger::Pinky);
  const double B2 = m.mcpSpacing(0), B3 = m.mcpSpacing(1), B4 = m.mcpSpacing(2);
  const double q2 =
      std::asin((2 * B2 - (index.width_dip + middle.width_dip)) / (2 * index.restingLength()));
  const double q4 =
      std::asin((2 * B3 - (ring.width_dip + middle.width_dip)) / (2 * ring.restingLength()));
  const double q5 =
      std::asin((2 * (B4 + B3) - (pinky.width_dip + 2 * ring.width_pip + middle.width_pip)) /
                (2 * pinky.restingLength()));
  // Signs: the index turns toward -y (the middle finger), ring and pinky toward +y.
  EXPECT_NEAR(index.convergence_twist, -q2, 1e-15);
  EXPECT_EQ(middle.convergence_twist, 0.0);
  EXPECT_NEAR(ring.convergence_twist, q4, 1e-15);
  EXPECT_NEAR(pinky.convergence_twist, q5, 1e-15);
  EXPECT_LT(index.convergence_twist, 0.0);
  EXPECT_GT(ring.convergence_twist, 0.0);
  EXPECT_GT(pinky.convergence_twist, 0.0);
}

TEST(HandModel, RestFramesAreRadiationThenConvergenceTwist) {
  const HandModel& m = HandModel::standard();
  const double radiation_deg[] = {-8, 0, 4, 14};
  for (Finger f : kFingers) {
    const FingerGeometry& g = m.finger(f);
    EXPECT_NEAR(toDegrees(g.radiation), radiation_deg[index(f)], 1e-12);
    const Mat3 expected = (Eigen::AngleAxisd(g.radiation, Vec3::UnitX()) *
                           Eigen::AngleAxisd(g.convergence_twist, Vec3::UnitZ()))
                              .toRotationMatrix();
    EXPECT_TRUE(g.rest_rotation.isApprox(expected, 1e-14)) << name(f);
  }
}

// Model-spec §3.1 step 3: the MCPs keep the separations B_i in the palm's
// transverse plane and lie on the arch to which the twisted y axes are
// tangent: each step points along the mean of its two fingers' twisted y.
TEST(HandModel, McpsLieOnTheArchWithTheirSpacing) {
  const HandModel& m = HandModel::standard();
  auto xy = [&](Finger f) {
    const Vec3& p = m.finger(f).mcp_position;
    return Eigen::Vector2d(p.x(), p.y());
  };
  auto yAxis = [&](Finger f) {
    const Vec3 y = m.finger(f).rest_rotation.col(1);
    return Eigen::Vector2d(y.x(), y.y()).normalized();
  };
  const Finger order[] = {Finger::Index, Finger::Middle, Finger::Ring, Finger::Pinky};
  for (int gap = 0; gap < 3; ++gap) {
    const Finger a = order[gap], b = order[gap + 1];
    const Eigen::Vector2d step = xy(a) - xy(b);  // toward the thumb side
    EXPECT_NEAR(step.norm(), m.mcpSpacing(gap), kLengthMm) << "gap " << gap;
    const Eigen::Vector2d tangent = (yAxis(a) + yAxis(b)).normalized();
    EXPECT_NEAR(step.normalized().dot(tangent), 1.0, 1e-12) << "gap " << gap;
  }
  EXPECT_EQ(m.finger(Finger::Middle).mcp_position.head<2>(), Eigen::Vector2d::Zero());
  // The transverse arch is concave on the palmar side: the outer MCPs sit
  // further out of the palm (+x) than the middle one.
  EXPECT_GT(m.finger(Finger::Index).mcp_position.x(), 0.0);
  EXPECT_GT(m.finger(Finger::Pinky).mcp_position.x(), 0.0);
  // The knuckle line falls toward the little finger (Figure 2).
  EXPECT_GT(m.finger(Finger::Middle).mcp_position.z(), m.finger(Finger::Ring).mcp_position.z());
  EXPECT_GT(m.finger(Finger::Ring).mcp_position.z(), m.finger(Finger::Pinky).mcp_position.z());
}

TEST(HandModel, LengthsScaleWithHandLengthAndWidthsWithBreadth) {
  HandModelSettings big;
  big.hand_length_mm = 2 * 190.0;
  big.hand_breadth_mm = 84.0;
  Result<HandModel> longer = HandModel::create(big);
  ASSERT_TRUE(longer.ok()) << longer.error();
  const HandModel& base = HandModel::standard();
  for (Finger f : kFingers) {
    EXPECT_NEAR(longer.value().finger(f).proximal_length, 2 * base.finger(f).proximal_length,
                1e-12);
    EXPECT_NEAR(longer.value().finger(f).width_dip, base.finger(f).width_dip, 1e-12);
  }
  // Scaling both keeps the twists (the formulas are ratios of lengths).
  HandModelSettings both;
  both.hand_length_mm = 1.5 * 190.0;
  both.hand_breadth_mm = 1.5 * 84.0;
  Result<HandModel> scaled = HandModel::create(both);
  ASSERT_TRUE(scaled.ok());
  for (Finger f : kFingers)
    EXPECT_NEAR(scaled.value().finger(f).convergence_twist, base.finger(f).convergence_twist,
                1e-14);
}

TEST(HandModel, RejectsInvalidSettingsWithAReason) {
  HandModelSettings negative;
  negative.hand_length_mm = -1;
  Result<HandModel> r = HandModel::create(negative);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("hand_length_mm"), std::string::npos) << r.error();

  HandModelSettings inverted;
  inverted.limits.finger_pip = {0.0, -10.0};
  r = HandModel::create(inverted);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("min < max"), std::string::npos) << r.error();

  HandModelSettings impossible;  // a breadth that makes |asin argument| > 1
  impossible.hand_breadth_mm = 5000;
  r = HandModel::create(impossible);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("convergence twist"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace handshape
