// Cross-check of forwardKinematics against two independent implementations of
// the same 16-body tree: Orocos KDL and MuJoCo (reference_hand.h). Both are
// built from HandModel's geometry numbers alone, so a wrong rotation order,
// sign, axis or offset in our FK shows up as a disagreement here.

#include "handshape/controls/controls.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <gtest/gtest.h>

#include "reference_hand.h"
#include "support/random_controls.h"
#include "support/tolerances.h"
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace handshape {
namespace {

using reference::KdlHand;
using reference::MujocoHand;
using testing::kPositionCrossCheckMm;
using testing::kRotationCrossCheck;

// Poses per sweep: enough to visit every joint's range many times, small
// enough that the whole file runs in well under a second (KDL and MuJoCo take
// about a microsecond each per pose).
constexpr int kSamples = 3000;

std::string describe(const HandshapeControls& c) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < kControlCount; ++i)
    s << name(static_cast<Control>(i)) << "=" << get(c, static_cast<Control>(i)) << " ";
  return s.str();
}

// Largest landmark and body disagreement between two poses, and where.
struct Disagreement {
  double position_mm = 0;
  std::string position_where;
  double rotation = 0;
  std::string rotation_where;
};

Disagreement compare(const HandPose& ours, const HandPose& ref, bool with_bodies) {
  Disagreement d;
  auto position = [&](const Vec3& a, const Vec3& b, std::string_view where) {
    const double e = (a - b).cwiseAbs().maxCoeff();
    if (!(e <= d.position_mm)) {  // also catches NaN
      d.position_mm = e;
      d.position_where = where;
    }
  };
  for (std::size_t l = 0; l < kLandmarkCount; ++l)
    position(ours.landmarks[l], ref.landmarks[l], kLandmarkNames[l]);
  if (with_bodies) {
    for (std::size_t b = 0; b < kBodyCount; ++b) {
      position(ours.bodies[b].translation, ref.bodies[b].translation, kBodyNames[b]);
      const double e = (ours.bodies[b].rotation - ref.bodies[b].rotation).cwiseAbs().maxCoeff();
      if (!(e <= d.rotation)) {
        d.rotation = e;
        d.rotation_where = kBodyNames[b];
      }
    }
  }
  return d;
}

// Compares one pose and records a failure naming the pose and the worst
// landmark or body. Returns false on a disagreement.
bool agrees(const HandPose& ours, const HandPose& ref, bool with_bodies,
            const std::string& context) {
  const Disagreement d = compare(ours, ref, with_bodies);
  const bool ok = d.position_mm <= kPositionCrossCheckMm && d.rotation <= kRotationCrossCheck;
  if (!ok)
    ADD_FAILURE() << context << "\n  worst position: " << d.position_where << " off by "
                  << d.position_mm << " mm\n  worst rotation: " << d.rotation_where << " off by "
                  << d.rotation;
  return ok;
}

// Joint angles over whole turns, far beyond every limit: FK must agree with
// the references for any angle, not only for the clamped ones.
JointAngles randomJointAngles(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2 * std::numbers::pi, 2 * std::numbers::pi);
  JointAngles a;
  a.thumb = {u(rng), u(rng), u(rng), u(rng), u(rng)};
  for (FingerJoints& f : a.fingers) f = {u(rng), u(rng), u(rng), u(rng), u(rng)};
  return a;
}

// A hand other than the default, so that geometry read from the wrong finger
// or the wrong field cannot go unnoticed by coincidence of the defaults.
const HandModel& smallHand() {
  static const HandModel model = [] {
    HandModelSettings s;
    s.hand_length_mm = 168.0;
    s.hand_breadth_mm = 77.0;
    s.fingers.radiation_deg = {-10.0, 1.0, 5.0, 16.0};
    s.thumb.rest_twist_deg = -80.0;
    Result<HandModel> r = HandModel::create(s);
    HANDSHAPE_ASSERT(r.ok(), "the small test hand must build");
    return std::move(r).value();
  }();
  return model;
}

// Landmarks at 0 .. 250 mm from the wrist: the sweep's poses must spread the
// tips over that volume, or the comparison would be weaker than it looks.
void expectVariedTips(const std::vector<Vec3>& tips) {
  Vec3 lo = tips.front(), hi = tips.front();
  for (const Vec3& t : tips) {
    lo = lo.cwiseMin(t);
    hi = hi.cwiseMax(t);
  }
  EXPECT_GT((hi - lo).minCoeff(), 50.0) << "index tips spanned " << (hi - lo).transpose();
}

class CrossCheck : public ::testing::TestWithParam<const HandModel*> {};

TEST_P(CrossCheck, KdlBuildsTheRestFramesFromRadiationAndConvergence) {
  // The rest frame M_i = R_x(radiation) · R_z(q_i) (§3.1), built by KDL.
  for (Finger f : kFingers) {
    const FingerGeometry& g = GetParam()->finger(f);
    const KDL::Rotation r =
        KDL::Rotation::RotX(g.radiation) * KDL::Rotation::RotZ(g.convergence_twist);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(g.rest_rotation(i, j), r(i, j), kRotationCrossCheck) << name(f);
  }
}

TEST_P(CrossCheck, KdlAgreesOnEveryBodyAndLandmarkForRandomControls) {
  const HandModel& model = *GetParam();
  KdlHand kdl(model);
  std::mt19937_64 rng(20240611);
  HandPose ours, ref;
  std::vector<Vec3> tips;
  int failures = 0;
  for (int i = 0; i < kSamples && failures < 5; ++i) {
    // A third of the samples within the limits, the rest up to a quarter of
    // each range beyond them (clamped by jointAngles).
    const HandshapeControls c = testing::randomControls(rng, model.limits(), i % 3 ? 0.25 : 0.0);
    const JointAngles a = jointAngles(model, c);
    forwardKinematics(model, a, ours);
    kdl.pose(a, ref);
    failures += agrees(ours, ref, true, "KDL, controls " + describe(c)) ? 0 : 1;
    tips.push_back(ref.landmarks[index(Landmark::IndexTip)]);
  }
  expectVariedTips(tips);
}

TEST_P(CrossCheck, MujocoAgreesOnEveryBodyAndLandmarkForRandomControls) {
  const HandModel& model = *GetParam();
  MujocoHand mujoco(model);
  std::mt19937_64 rng(7741);
  HandPose ours, ref;
  std::vector<Vec3> tips;
  int failures = 0;
  for (int i = 0; i < kSamples && failures < 5; ++i) {
    const HandshapeControls c = testing::randomControls(rng, model.limits(), i % 3 ? 0.25 : 0.0);
    const JointAngles a = jointAngles(model, c);
    forwardKinematics(model, a, ours);
    mujoco.setJoints(a);
    mujoco.kinematics();
    mujoco.read(ref);
    failures += agrees(ours, ref, true, "MuJoCo, controls " + describe(c)) ? 0 : 1;
    tips.push_back(ref.landmarks[index(Landmark::IndexTip)]);
  }
  expectVariedTips(tips);
}

TEST_P(CrossCheck, BothAgreeForJointAnglesFarBeyondTheLimits) {
  const HandModel& model = *GetParam();
  KdlHand kdl(model);
  MujocoHand mujoco(model);
  std::mt19937_64 rng(99);
  HandPose ours, ref;
  int failures = 0;
  for (int i = 0; i < kSamples && failures < 5; ++i) {
    const JointAngles a = randomJointAngles(rng);
    forwardKinematics(model, a, ours);
    kdl.pose(a, ref);
    failures +=
        agrees(ours, ref, true, "KDL, raw joint angles, sample " + std::to_string(i)) ? 0 : 1;
    mujoco.setJoints(a);
    mujoco.kinematics();
    mujoco.read(ref);
    failures +=
        agrees(ours, ref, true, "MuJoCo, raw joint angles, sample " + std::to_string(i)) ? 0 : 1;
  }
}

TEST_P(CrossCheck, BothAgreeAtTheCornersOfTheControlRanges) {
  // Every control at its minimum, at its maximum, and alternating: the
  // extreme poses (full fist, full hyperextension, thumb across the palm).
  const HandModel& model = *GetParam();
  KdlHand kdl(model);
  MujocoHand mujoco(model);
  HandPose ours, ref;
  for (int pattern = 0; pattern < 4; ++pattern) {
    HandshapeControls c;
    for (int i = 0; i < kControlCount; ++i) {
      const RangeDeg r = controlRange(model.limits(), static_cast<Control>(i));
      const bool high = pattern == 1 || (pattern == 2 && i % 2 == 0) || (pattern == 3 && i % 2);
      set(c, static_cast<Control>(i), high ? r.max : r.min);
    }
    const JointAngles a = jointAngles(model, c);
    forwardKinematics(model, a, ours);
    kdl.pose(a, ref);
    agrees(ours, ref, true, "KDL, corner " + describe(c));
    mujoco.setJoints(a);
    mujoco.kinematics();
    mujoco.read(ref);
    agrees(ours, ref, true, "MuJoCo, corner " + describe(c));
  }
}

TEST_P(CrossCheck, MujocoAgreesWithARootTransform) {
  // PoseOptions::root places the palm in the world; in MuJoCo it is the palm
  // body's position and orientation.
  const HandModel& model = *GetParam();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int r = 0; r < 5; ++r) {
    PoseOptions options;
    // Braces: drawn in order with every compiler (a call's arguments are not).
    options.root.rotation = Quat{u(rng), u(rng), u(rng), u(rng)}.normalized().toRotationMatrix();
    options.root.translation = Vec3{u(rng), u(rng), u(rng)} * 500.0;
    MujocoHand mujoco(model, options.root);
    HandPose ours, ref;
    int failures = 0;
    for (int i = 0; i < kSamples / 10 && failures < 3; ++i) {
      const HandshapeControls c = testing::randomControls(rng, model.limits(), 0.1);
      const JointAngles a = jointAngles(model, c);
      forwardKinematics(model, a, ours, options);
      mujoco.setJoints(a);
      mujoco.kinematics();
      mujoco.read(ref);
      failures += agrees(ours, ref, true, "MuJoCo with a root, controls " + describe(c)) ? 0 : 1;
    }
  }
}

// The pose seen from the forearm: every body and landmark of `pose` in the
// frame HandPose::forearm (docs/conventions.md, "Wrist and forearm").
HandPose inForearmFrame(const HandPose& pose) {
  const Mat3 back = pose.forearm.rotation.transpose();
  const Transform to_forearm{back, -(back * pose.forearm.translation)};
  HandPose out = pose;
  for (Transform& t : out.bodies) t = to_forearm * t;
  for (Vec3& p : out.landmarks) p = to_forearm.apply(p);
  return out;
}

// Wrist angles (degrees) within each range and up to a quarter of it beyond.
WristAngles randomWrist(std::mt19937_64& rng, const JointLimits& limits) {
  const auto in = [&](const RangeDeg& r) {
    const double margin = 0.25 * (r.max - r.min);
    return std::uniform_real_distribution<double>(r.min - margin, r.max + margin)(rng);
  };
  return {in(limits.wrist_flexion), in(limits.wrist_deviation), in(limits.forearm_rotation)};
}

// The reference hands with a wrist: KDL's wrist chain in front of its digit
// chains, MuJoCo's forearm body with three hinges above the palm. Landmarks
// and bodies in the forearm's frame agree for random wrist angles and
// controls.
TEST_P(CrossCheck, BothAgreeInTheForearmFrameForRandomWristAngles) {
  const HandModel& model = *GetParam();
  KdlHand kdl(model);
  MujocoHand mujoco(model, Transform::identity(), /*wrist=*/true);
  std::mt19937_64 rng(20261224);
  HandPose ours, kdl_palm, ref;
  int failures = 0;
  double largest_move_mm = 0;
  for (int i = 0; i < kSamples && failures < 5; ++i) {
    const HandshapeControls c = testing::randomControls(rng, model.limits(), i % 3 ? 0.25 : 0.0);
    const WristAngles w = randomWrist(rng, model.limits());
    const JointAngles a = jointAngles(model, c);
    forwardKinematics(model, a, ours, {.wrist = w});
    const HandPose seen = inForearmFrame(ours);
    std::ostringstream context;
    context << "wrist flexion " << w.flexion << " deviation " << w.deviation << " rotation "
            << w.forearm_rotation << ", controls " << describe(c);

    mujoco.setJoints(a);
    mujoco.setWrist(w);
    mujoco.kinematics();
    mujoco.read(ref);
    failures += agrees(seen, ref, true, "MuJoCo, " + context.str()) ? 0 : 1;

    kdl.pose(a, kdl_palm);
    const Transform wrist = reference::kdlForearmFromPalm(w);
    for (Transform& t : kdl_palm.bodies) t = wrist * t;
    for (Vec3& p : kdl_palm.landmarks) p = wrist.apply(p);
    failures += agrees(seen, kdl_palm, true, "KDL, " + context.str()) ? 0 : 1;

    const std::size_t tip = index(Landmark::MiddleTip);
    largest_move_mm = std::max(largest_move_mm, (seen.landmarks[tip] - ours.landmarks[tip]).norm());
  }
  // The wrist moved the tips a lot, so the agreement is not that of a
  // straight wrist.
  EXPECT_GT(largest_move_mm, 100.0);
}

INSTANTIATE_TEST_SUITE_P(Hands, CrossCheck, ::testing::Values(&HandModel::standard(), &smallHand()),
                         [](const ::testing::TestParamInfo<const HandModel*>& hand) {
                           return hand.index == 0 ? std::string("StandardHand")
                                                  : std::string("SmallHand");
                         });

}  // namespace
}  // namespace handshape
