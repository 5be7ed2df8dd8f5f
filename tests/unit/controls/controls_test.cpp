// One test per correlation of §3.1, §3.2, §3.3 and §4, and the clamp rules.
#include "handshape/controls/controls.h"

#include <gtest/gtest.h>

#include "support/contract_violation.h"
#include "support/tolerances.h"
#include <cmath>
#include <limits>

namespace handshape {
namespace {

using testing::kAngleExactDeg;

const JointLimits kLimits{};

double deg(double radians) { return toDegrees(radians); }

TEST(FingerCorrelations, HookAloneSetsDipToTwoThirdsOfPip) {
  for (double hook : {0.0, 15.0, 45.0, 90.0, 120.0}) {
    const FingerJoints j = fingerJoints(kLimits, {.spread = 0, .bend = 0, .hook = hook});
    EXPECT_NEAR(deg(j.pip), hook, kAngleExactDeg);
    EXPECT_NEAR(deg(j.dip), 2.0 / 3.0 * hook, kAngleExactDeg);
    EXPECT_EQ(j.mcp_bend, 0.0);
  }
}

TEST(FingerCorrelations, BendMovesOnlyTheMcpUpTo90) {
  for (double bend : {-15.0, 0.0, 30.0, 89.0, 90.0}) {
    const FingerJoints j = fingerJoints(kLimits, {.spread = 0, .bend = bend, .hook = 0});
    EXPECT_NEAR(deg(j.mcp_bend), bend, kAngleExactDeg);
    EXPECT_EQ(j.pip, 0.0);
    EXPECT_EQ(j.dip, 0.0);
  }
}

TEST(FingerCorrelations, BendBeyond90MovesOnlyThePip) {
  for (double bend : {91.0, 150.0, 210.0}) {
    const FingerJoints j = fingerJoints(kLimits, {.spread = 0, .bend = bend, .hook = 0});
    EXPECT_NEAR(deg(j.mcp_bend), 90.0, kAngleExactDeg);
    EXPECT_NEAR(deg(j.pip), bend - 90.0, kAngleExactDeg);
    EXPECT_EQ(j.dip, 0.0) << "the PIP bends independently of the DIP (§3.3)";
  }
}

TEST(FingerCorrelations, PipIsTheMaximumOfBendAndHook) {
  // Bend's PIP part larger than the hook: the bend wins, the DIP follows the hook.
  FingerJoints j = fingerJoints(kLimits, {.spread = 0, .bend = 170, .hook = 30});
  EXPECT_NEAR(deg(j.pip), 80.0, kAngleExactDeg);
  EXPECT_NEAR(deg(j.dip), 20.0, kAngleExactDeg);
  // Hook larger: the hook wins.
  j = fingerJoints(kLimits, {.spread = 0, .bend = 120, .hook = 60});
  EXPECT_NEAR(deg(j.pip), 60.0, kAngleExactDeg);
  EXPECT_NEAR(deg(j.dip), 40.0, kAngleExactDeg);
}

TEST(FingerCorrelations, SpreadTwistIsTenDegreesAtEachSpreadLimit) {
  EXPECT_NEAR(deg(fingerJoints(kLimits, {.spread = 30}).mcp_twist), 10.0, kAngleExactDeg);
  EXPECT_NEAR(deg(fingerJoints(kLimits, {.spread = -25}).mcp_twist), -10.0, kAngleExactDeg);
  EXPECT_EQ(fingerJoints(kLimits, {.spread = 0}).mcp_twist, 0.0);
  // Linear in between, with the slope of its own side.
  EXPECT_NEAR(deg(fingerJoints(kLimits, {.spread = 15}).mcp_twist), 5.0, kAngleExactDeg);
  EXPECT_NEAR(deg(fingerJoints(kLimits, {.spread = -12.5}).mcp_twist), -5.0, kAngleExactDeg);
  EXPECT_NEAR(deg(fingerJoints(kLimits, {.spread = 20}).mcp_spread), 20.0, kAngleExactDeg);
}

TEST(ThumbCorrelations, OppositionTwistIsZeroBelow58DegreesOfSpread) {
  // 60% of the spread range [10, 90] is 58 degrees (§3.2).
  for (double spread : {10.0, 30.0, 57.9, 58.0})
    EXPECT_EQ(thumbJoints(kLimits, {.spread = spread, .bend = 60}).cmc_twist, 0.0) << spread;
  EXPECT_GT(thumbJoints(kLimits, {.spread = 58.5, .bend = 60}).cmc_twist, 0.0);
}

TEST(ThumbCorrelations, OppositionTwistReaches45AtFullSpread) {
  EXPECT_NEAR(deg(thumbJoints(kLimits, {.spread = 90, .bend = 60}).cmc_twist), 45.0,
              kAngleExactDeg);
  EXPECT_NEAR(deg(thumbJoints(kLimits, {.spread = 74, .bend = 60}).cmc_twist), 22.5,
              kAngleExactDeg);
}

TEST(ThumbCorrelations, OppositionTwistIsScaledDownBelow20DegreesOfBend) {
  const double at0 = thumbJoints(kLimits, {.spread = 90, .bend = 0}).cmc_twist;
  const double at10 = thumbJoints(kLimits, {.spread = 90, .bend = 10}).cmc_twist;
  const double at60 = thumbJoints(kLimits, {.spread = 90, .bend = 60}).cmc_twist;
  EXPECT_LT(at0, at60);
  EXPECT_LT(at0, at10);
  EXPECT_LT(at10, at60);
  EXPECT_NEAR(deg(at10), 22.5, kAngleExactDeg);  // the linear ramp θ / 20°
  EXPECT_EQ(thumbJoints(kLimits, {.spread = 90, .bend = -25}).cmc_twist, 0.0);
  EXPECT_NEAR(deg(thumbJoints(kLimits, {.spread = 90, .bend = 20}).cmc_twist), 45.0,
              kAngleExactDeg);
}

TEST(ThumbCorrelations, HingesPassThrough) {
  const ThumbJoints j = thumbJoints(kLimits, {.spread = 40, .bend = 70, .mcp = 30, .ip = -10});
  EXPECT_NEAR(deg(j.cmc_spread), 40, kAngleExactDeg);
  EXPECT_NEAR(deg(j.cmc_bend), 70, kAngleExactDeg);
  EXPECT_NEAR(deg(j.mcp), 30, kAngleExactDeg);
  EXPECT_NEAR(deg(j.ip), -10, kAngleExactDeg);
}

TEST(Controls, NamesAreUniqueAndAddressTheRightField) {
  HandshapeControls c;
  for (int i = 0; i < kControlCount; ++i) set(c, static_cast<Control>(i), 100.0 + i);
  EXPECT_EQ(c.thumb.spread, 100.0);
  EXPECT_EQ(c.thumb.ip, 103.0);
  EXPECT_EQ(c.finger(Finger::Index).spread, 104.0);
  EXPECT_EQ(c.finger(Finger::Pinky).hook, 115.0);
  EXPECT_EQ(name(Control::RingBend), "ring.bend");
  EXPECT_EQ(name(Control::ThumbIp), "thumb.ip");
  for (int i = 0; i < kControlCount; ++i) {
    EXPECT_EQ(get(c, static_cast<Control>(i)), 100.0 + i);
    for (int k = 0; k < i; ++k)
      EXPECT_NE(name(static_cast<Control>(i)), name(static_cast<Control>(k)));
  }
}

TEST(Controls, RangesSpanEachMotionFully) {
  EXPECT_EQ(controlRange(kLimits, Control::IndexSpread).min, -25.0);
  EXPECT_EQ(controlRange(kLimits, Control::IndexSpread).max, 30.0);
  EXPECT_EQ(controlRange(kLimits, Control::MiddleBend).min, -15.0);
  EXPECT_EQ(controlRange(kLimits, Control::MiddleBend).max, 90.0 + 120.0);
  EXPECT_EQ(controlRange(kLimits, Control::PinkyHook).max, 120.0);
  EXPECT_EQ(controlRange(kLimits, Control::ThumbSpread).min, 10.0);
  EXPECT_EQ(controlRange(kLimits, Control::ThumbBend).max, 120.0);
  EXPECT_EQ(controlRange(kLimits, Control::ThumbMcp).max, 55.0);
  EXPECT_EQ(controlRange(kLimits, Control::ThumbIp).min, -15.0);
}

TEST(Controls, EveryLimitClampsAndIsReported) {
  const HandModel& model = HandModel::standard();
  for (int i = 0; i < kControlCount; ++i) {
    const auto c = static_cast<Control>(i);
    const RangeDeg range = controlRange(model.limits(), c);
    for (const double asked : {range.min - 7.5, range.max + 7.5}) {
      SCOPED_TRACE(std::string(name(c)) + " asked " + std::to_string(asked));
      HandshapeControls controls;
      set(controls, c, asked);
      ClampReport report;
      const JointAngles clamped = jointAngles(model, controls, &report);
      ASSERT_EQ(report.count, 1);
      EXPECT_EQ(report.items[0].control, c);
      EXPECT_EQ(report.items[0].asked, asked);
      const double bound = asked < range.min ? range.min : range.max;
      EXPECT_EQ(report.items[0].used, bound);
      // The clamped pose equals the pose asked at the bound itself.
      HandshapeControls at_bound;
      set(at_bound, c, bound);
      ClampReport none;
      const JointAngles expected = jointAngles(model, at_bound, &none);
      EXPECT_TRUE(none.empty());
      EXPECT_EQ(clamped.thumb.cmc_spread, expected.thumb.cmc_spread);
      EXPECT_EQ(clamped.thumb.cmc_bend, expected.thumb.cmc_bend);
      EXPECT_EQ(clamped.thumb.mcp, expected.thumb.mcp);
      EXPECT_EQ(clamped.thumb.ip, expected.thumb.ip);
      for (Finger f : kFingers) {
        EXPECT_EQ(clamped.finger(f).mcp_spread, expected.finger(f).mcp_spread);
        EXPECT_EQ(clamped.finger(f).mcp_bend, expected.finger(f).mcp_bend);
        EXPECT_EQ(clamped.finger(f).pip, expected.finger(f).pip);
        EXPECT_EQ(clamped.finger(f).dip, expected.finger(f).dip);
      }
    }
  }
}

TEST(Controls, SeveralClampsAreAllReportedInControlOrder) {
  HandshapeControls controls;
  controls.thumb.spread = 0;                 // below 10
  controls.finger(Finger::Ring).hook = 500;  // above 120
  controls.finger(Finger::Index).bend = 60;  // in range
  ClampReport report;
  (void)jointAngles(HandModel::standard(), controls, &report);
  ASSERT_EQ(report.count, 2);
  EXPECT_EQ(report.items[0].control, Control::ThumbSpread);
  EXPECT_EQ(report.items[1].control, Control::RingHook);
  EXPECT_EQ(report.items[1].used, 120.0);
}

TEST(Controls, NeutralHandIsInRange) {
  ClampReport report;
  (void)jointAngles(HandModel::standard(), HandshapeControls{}, &report);
  EXPECT_TRUE(report.empty());
}

TEST(Controls, NonFiniteControlIsAContractViolation) {
  HandshapeControls controls;
  controls.finger(Finger::Middle).bend = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)jointAngles(HandModel::standard(), controls), testing::ContractViolation);
}

}  // namespace
}  // namespace handshape
