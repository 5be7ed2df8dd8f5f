// The fitter's templated kinematics must be the FK's maths: same landmarks to
// 1e-9 mm for random controls, in range and out of range (both clamp).

#include "handshape/fitting/templated_kinematics.h"

#include "handshape/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include "residuals.h"
#include "support/tolerances.h"
#include "synthetic.h"
#include <ceres/jet.h>
#include <random>

namespace handshape {
namespace {

void expectChainsMatchFk(const HandModel& model, const HandshapeControls& c) {
  HandPose pose;
  poseFromControls(model, c, pose);
  fitting::ChainLandmarks<double> chain;
  const double thumb[4] = {c.thumb.spread, c.thumb.bend, c.thumb.mcp, c.thumb.ip};
  fitting::thumbChainLandmarks(model.thumb(), model.limits(), thumb, chain);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LT((chain[k] - pose.landmarks[index(Landmark::ThumbCmc) + k]).norm(),
              testing::kPositionCrossCheckMm)
        << "thumb landmark " << k;
  for (Finger f : kFingers) {
    const FingerControls& fc = c.finger(f);
    const double controls[3] = {fc.spread, fc.bend, fc.hook};
    fitting::fingerChainLandmarks(model.finger(f), model.limits(), controls, chain);
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_LT((chain[k] - pose.landmarks[index(mcpLandmark(f)) + k]).norm(),
                testing::kPositionCrossCheckMm)
          << name(f) << " landmark " << k;
  }
}

TEST(TemplatedKinematics, MatchesForwardKinematicsForRandomControls) {
  std::mt19937 rng(7);
  const HandModel& model = HandModel::standard();
  for (int trial = 0; trial < 500; ++trial)
    expectChainsMatchFk(model, testing::randomControls(rng, model.limits()));
}

TEST(TemplatedKinematics, MatchesForwardKinematicsOutOfRangeAndOnAnotherModel) {
  std::mt19937 rng(8);
  HandModelSettings settings;
  settings.hand_length_mm = 172;
  settings.hand_breadth_mm = 77;
  const Result<HandModel> small = HandModel::create(settings);
  ASSERT_TRUE(small.ok());
  std::uniform_real_distribution<double> wild(-200.0, 300.0);
  for (int trial = 0; trial < 200; ++trial) {
    HandshapeControls c;
    for (int i = 0; i < kControlCount; ++i) set(c, static_cast<Control>(i), wild(rng));
    expectChainsMatchFk(small.value(), c);
  }
}

TEST(TemplatedKinematics, MatchesAtTheCorrelationKinks) {
  // bend exactly 90 (MCP saturates), PIP from bend equal to hook, thumb
  // spread at the twist onset (58) and bend at the twist ramp's end (20).
  const HandModel& model = HandModel::standard();
  HandshapeControls c;
  c.thumb = {58.0, 20.0, 10.0, 10.0};
  c.fingers[0] = {0.0, 90.0, 0.0};
  c.fingers[1] = {-25.0, 150.0, 60.0};
  c.fingers[2] = {30.0, 210.0, 120.0};
  c.fingers[3] = {0.0, -15.0, 0.0};
  expectChainsMatchFk(model, c);
}

// The finger derivatives in closed form (residuals.h) are the Jets' to
// rounding.
constexpr double kDerivativeVsJetsMmPerDeg = 1e-12;
constexpr double kPositionVsTemplatedMm = 1e-12;

void expectFingerDerivativesMatchJets(const HandModel& model, const FingerControls& fc) {
  using J3 = ceres::Jet<double, 3>;
  for (Finger f : kFingers) {
    const double controls[3] = {fc.spread, fc.bend, fc.hook};
    fitting::ChainLandmarks<double> chain;
    std::array<Mat3, 4> d;
    fitting::fingerChainLandmarksWithDerivatives(model.finger(f), model.limits(), controls, chain,
                                                 d);
    const J3 jets_in[3] = {J3(fc.spread, 0), J3(fc.bend, 1), J3(fc.hook, 2)};
    fitting::ChainLandmarks<J3> jets;
    fitting::fingerChainLandmarks(model.finger(f), model.limits(), jets_in, jets);
    for (std::size_t k = 0; k < 4; ++k)
      for (int row = 0; row < 3; ++row) {
        EXPECT_NEAR(chain[k][row], jets[k][row].a, kPositionVsTemplatedMm)
            << name(f) << " landmark " << k;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(d[k](row, c), jets[k][row].v[c], kDerivativeVsJetsMmPerDeg)
              << name(f) << " landmark " << k << " row " << row << " control " << c << " at "
              << fc.spread << ", " << fc.bend << ", " << fc.hook;
      }
  }
}

TEST(TemplatedKinematics, FingerDerivativesMatchTheJets) {
  std::mt19937 rng(9);
  const HandModel& model = HandModel::standard();
  // In range (both branches of PIP = max(bend - 90, hook)), out of range
  // (clamps hold: slope 0), and exactly on the kinks (the branch taken).
  std::uniform_real_distribution<double> wild(-200.0, 300.0);
  for (int trial = 0; trial < 300; ++trial) {
    expectFingerDerivativesMatchJets(model,
                                     testing::randomControls(rng, model.limits()).fingers[0]);
    expectFingerDerivativesMatchJets(model, {wild(rng), wild(rng), wild(rng)});
  }
  for (const FingerControls& kink :
       {FingerControls{0.0, 90.0, 0.0}, FingerControls{-25.0, 150.0, 60.0},
        FingerControls{30.0, 210.0, 120.0}, FingerControls{0.0, -15.0, 0.0}})
    expectFingerDerivativesMatchJets(model, kink);
}

}  // namespace
}  // namespace handshape
