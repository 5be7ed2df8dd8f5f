// Orientation from the arm (docs/fitting.md, "Orientation from the arm"):
// the wrist's angles read back from an elbow and a shoulder placed by
// forearmFromPalm; U and H (K and P) posed with their library orientations
// and told apart by the nearest-shape reading only when the arm is there; the
// hand's fit the same with and without the arm; the real .pose files.

#include "handshape/fitting/arm.h"

#include "handshape/controls/orientation.h"
#include "handshape/fitting/fitter.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/fitting/observations.h"
#include "handshape/formats/pose_format.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "support/external_data.h"
#include "synthetic.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace handshape {
namespace {

const HandModel& model() { return HandModel::standard(); }

// The closed form inverts forearmFromPalm exactly: what is left is rounding.
constexpr double kClosedFormDeg = 1e-9;
// Through a noise-free fit of the hand, whose palm rotation is recovered to
// well under 0.1° (docs/fitting.md, "Measured": controls within 1°,
// landmark residuals < 0.05 mm over a 90 mm palm, ~0.03°); the wrist angles
// inherit that.
constexpr double kFittedWristDeg = 0.2;
// A forearm and an upper arm of an adult (elbow to wrist, shoulder to
// elbow), mm: the reading does not depend on them, only on directions.
constexpr double kForearmMm = 260.0;
constexpr double kUpperArmMm = 300.0;
constexpr double kShoulderWidthMm = 360.0;

// The camera's frame as the world (arm.h, SignerFrameSource::Camera): the
// signer's space from the world.
Mat3 signerFromCamera() {
  Mat3 m;
  m << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return m;
}

// The arm that holds a hand with palm frame `world_from_palm` at wrist angles
// `w`, the elbow bent by `elbow_bend_deg`: forearm and reference axes from
// forearmFromPalm (a left hand's mirrored, S F S), the shoulder in the
// plane of the forearm's z and the thumb's side (docs/fitting.md), the other
// shoulder along the signer's left-right.
ObservedArm armFor(const Transform& world_from_palm, Side side, const WristAngles& w,
                   double elbow_bend_deg, const Mat3& signer_from_world) {
  Mat3 palm_from_forearm = forearmFromPalm(w).transpose();
  if (side == Side::Left) {
    const Mat3 s = Vec3(1, -1, 1).asDiagonal();
    palm_from_forearm = s * palm_from_forearm * s;
  }
  const Mat3 world_from_forearm = world_from_palm.rotation * palm_from_forearm;
  const Vec3 z = world_from_forearm.col(2);
  // The thumb's side of the forearm, toward the shoulder at zero rotation:
  // +y of a right hand's frame, -y of a left hand's mirrored one.
  const Vec3 y = (side == Side::Left ? -1.0 : 1.0) * world_from_forearm.col(1);
  const double bend = elbow_bend_deg * kDegToRad;
  ObservedArm arm;
  arm.elbow.position_mm = world_from_palm.translation - kForearmMm * z;
  arm.elbow.weight = 1;
  arm.shoulder.position_mm =
      arm.elbow.position_mm + kUpperArmMm * (-std::cos(bend) * z + std::sin(bend) * y);
  arm.shoulder.weight = 1;
  // The other shoulder: toward the signer's left for a right hand.
  const Vec3 left = signer_from_world.transpose() * Vec3::UnitX();
  arm.other_shoulder.position_mm =
      arm.shoulder.position_mm + (side == Side::Right ? 1.0 : -1.0) * kShoulderWidthMm * left;
  arm.other_shoulder.weight = 1;
  return arm;
}

void expectWristNear(const WristAngles& a, const WristAngles& b, double tol) {
  EXPECT_NEAR(a.flexion, b.flexion, tol);
  EXPECT_NEAR(a.deviation, b.deviation, tol);
  EXPECT_NEAR(a.forearm_rotation, b.forearm_rotation, tol);
}

TEST(ArmFit, ReadsTheWristAnglesThatPlacedTheArm) {
  std::mt19937 rng(7);
  const JointLimits& limits = model().limits();
  std::uniform_real_distribution<double> flex(limits.wrist_flexion.min, limits.wrist_flexion.max);
  std::uniform_real_distribution<double> dev(limits.wrist_deviation.min,
                                             limits.wrist_deviation.max);
  std::uniform_real_distribution<double> rot(limits.forearm_rotation.min,
                                             limits.forearm_rotation.max);
  std::uniform_real_distribution<double> bend(30.0, 150.0);
  for (const Side side : {Side::Right, Side::Left})
    for (int i = 0; i < 200; ++i) {
      WristAngles w;
      w.flexion = flex(rng);
      w.deviation = dev(rng);
      w.forearm_rotation = rot(rng);
      const Transform root{testing::randomRotation(rng), Vec3(10.0 * i, -5.0, 400.0)};
      const ObservedArm arm = armFor(root, side, w, bend(rng), signerFromCamera());
      const std::optional<ArmFit> fit = fitArm(root, side, arm, limits);
      ASSERT_TRUE(fit.has_value());
      ASSERT_TRUE(fit->forearm_rotation_known);
      expectWristNear(fit->unclamped, w, kClosedFormDeg);
      EXPECT_FALSE(fit->clamped);
      EXPECT_EQ(fit->wrist, fit->unclamped);
    }
}

TEST(ArmFit, ClampsToTheJointLimitsAndSaysSo) {
  const JointLimits& limits = model().limits();
  WristAngles w;
  w.flexion = limits.wrist_flexion.max + 10;  // 90: past the 80 of flexion
  w.deviation = -10;
  w.forearm_rotation = 20;
  const Transform root;
  const std::optional<ArmFit> fit =
      fitArm(root, Side::Right, armFor(root, Side::Right, w, 90, signerFromCamera()), limits);
  ASSERT_TRUE(fit.has_value());
  EXPECT_TRUE(fit->clamped);
  EXPECT_NEAR(fit->unclamped.flexion, w.flexion, 1e-9);
  EXPECT_DOUBLE_EQ(fit->wrist.flexion, limits.wrist_flexion.max);
  EXPECT_NEAR(fit->wrist.deviation, w.deviation, 1e-9);
}

TEST(ArmFit, WithoutAShoulderOrAStraightElbowTheRotationIsUnknown) {
  const Transform root;
  WristAngles w;
  w.flexion = 15;
  w.deviation = 5;
  w.forearm_rotation = 40;
  ObservedArm arm = armFor(root, Side::Right, w, 90, signerFromCamera());
  arm.shoulder.weight = 0;
  std::optional<ArmFit> fit = fitArm(root, Side::Right, arm, model().limits());
  ASSERT_TRUE(fit.has_value());
  EXPECT_FALSE(fit->forearm_rotation_known);
  EXPECT_FALSE(fit->elbow_bend_deg.has_value());
  EXPECT_NEAR(fit->wrist.flexion, 15, kClosedFormDeg);
  EXPECT_NEAR(fit->wrist.deviation, 5, kClosedFormDeg);
  EXPECT_EQ(fit->wrist.forearm_rotation, 0);
  // Only one shoulder: the signer's left-right falls back to the camera's.
  EXPECT_EQ(fit->signer_frame, SignerFrameSource::Camera);

  const ObservedArm straight = armFor(root, Side::Right, w, 10, signerFromCamera());
  fit = fitArm(root, Side::Right, straight, model().limits());
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(*fit->elbow_bend_deg, 10, 1e-9);
  EXPECT_FALSE(fit->forearm_rotation_known);
  EXPECT_EQ(fit->signer_frame, SignerFrameSource::Shoulders);

  ObservedArm no_elbow = straight;
  no_elbow.elbow.weight = 0;
  EXPECT_FALSE(fitArm(root, Side::Right, no_elbow, model().limits()).has_value());
}

TEST(ArmFit, TheSignersFrameComesFromTheShoulders) {
  // A signer turned 30° to the camera's left about the vertical: the
  // shoulders say so, and a hand held in the signer's citation orientation
  // reads as citation in the signer's space.
  const Mat3 turn = Eigen::AngleAxisd(30 * kDegToRad, Vec3::UnitY()).toRotationMatrix();
  const Mat3 signer_from_world = signerFromCamera() * turn;
  const Transform root{signer_from_world.transpose() * HandOrientation{}.signerFromPalm(),
                       Vec3(0, 0, 500)};
  WristAngles w;
  w.flexion = -20;
  const ObservedArm arm = armFor(root, Side::Right, w, 90, signer_from_world);
  const std::optional<ArmFit> fit = fitArm(root, Side::Right, arm, model().limits());
  ASSERT_TRUE(fit.has_value());
  EXPECT_EQ(fit->signer_frame, SignerFrameSource::Shoulders);
  EXPECT_LT(orientationAngleDeg(fit->orientation, HandOrientation{}), 1e-6);
}

// The library's candidates as `handshape fit` ranks them: the distinct
// handshapes, and H, P, Q with their orientations, ranked only with one.
std::vector<NamedHandshape> candidatesWithOrientations() {
  std::vector<NamedHandshape> shapes;
  for (const LibraryEntry& e : HandshapeLibrary::builtin().entries()) {
    NamedHandshape s(e.id, e.handshape.controls);
    if (!e.same_handshape_as.empty()) {
      if (!e.handshape.orientation) continue;
      s.orientation = e.handshape.orientation;
      s.needs_orientation = true;
    }
    shapes.push_back(std::move(s));
  }
  return shapes;
}

const LibraryEntry& entry(std::string_view id) {
  const LibraryEntry* e = HandshapeLibrary::builtin().findId(id);
  EXPECT_NE(e, nullptr) << id;
  return *e;
}

struct PosedLetter {
  std::string id;
  ObservedLandmarks with_arm;
  ObservedLandmarks without_arm;
  WristAngles wrist;
};

// A letter posed on the model in its library orientation (signer's space,
// camera frame as the world), with the arm placed for known wrist angles.
PosedLetter posedLetter(std::string_view id, Side side, const WristAngles& w) {
  const LibraryEntry& e = entry(id);
  HandOrientation o = e.handshape.orientation.value_or(HandOrientation{});
  if (side == Side::Left) o = mirroredOrientation(o);
  testing::SyntheticHand h;
  h.controls = e.handshape.controls;
  h.side = side;
  h.scale = 1.0;
  h.root = {signerFromCamera().transpose() * o.signerFromPalm(), Vec3(40, 120, 600)};
  testing::updateLandmarks(model(), h);
  PosedLetter out;
  out.id = std::string(id);
  out.without_arm = ObservedLandmarks::allPresent(h.landmarks);
  out.with_arm = out.without_arm;
  out.with_arm.arm = armFor(h.root, side, w, 100, signerFromCamera());
  out.wrist = w;
  return out;
}

TEST(Fitter, TheArmGivesTheWristAndTellsHFromUAndPFromK) {
  const std::vector<NamedHandshape> shapes = candidatesWithOrientations();
  const HandshapeMatcher matcher(model(), shapes);
  // Wrist angles a signer may hold them with (inside the limits).
  WristAngles w;
  w.flexion = 12;
  w.deviation = -8;
  w.forearm_rotation = 35;
  // Each pair: the oriented letter and its partner, with the name that the
  // reading without an arm gives both.
  const std::vector<std::array<std::string_view, 2>> pairs = {{"u", "h"}, {"k", "p"}};
  for (const Side side : {Side::Right, Side::Left}) {
    FitOptions options;
    options.side = side;
    const Fitter fitter(model(), options);
    for (const auto& pair : pairs)
      for (const std::string_view id : pair) {
        SCOPED_TRACE(std::string(name(side)) + " " + std::string(id));
        const PosedLetter letter = posedLetter(id, side, w);
        const HandFit with = fitter.fit(letter.with_arm);
        const HandFit without = fitter.fit(letter.without_arm);
        ASSERT_TRUE(with.report.usable());
        ASSERT_TRUE(with.arm.has_value());
        EXPECT_FALSE(without.arm.has_value());
        expectWristNear(with.arm->wrist, w, kFittedWristDeg);
        EXPECT_TRUE(with.arm->forearm_rotation_known);
        EXPECT_EQ(with.arm->signer_frame, SignerFrameSource::Shoulders);
        // The hand's fit is the same, bit for bit, with or without the arm.
        EXPECT_EQ(with.controls, without.controls);
        EXPECT_EQ(with.root.rotation, without.root.rotation);
        EXPECT_EQ(with.root.translation, without.root.translation);
        EXPECT_EQ(with.scale, without.scale);
        EXPECT_EQ(with.report.final_cost, without.report.final_cost);
        EXPECT_EQ(with.report.iterations, without.report.iterations);

        const std::vector<HandshapeMatch> oriented =
            matcher.nearest(with.controls, 3, with.arm->orientation, side);
        ASSERT_FALSE(oriented.empty());
        EXPECT_EQ(oriented[0].name, std::string(id));
        ASSERT_TRUE(oriented[0].orientation_deg.has_value());
        EXPECT_LT(*oriented[0].orientation_deg, 1.0);
        // Without the arm both read as the partner without an orientation,
        // exactly as the candidates without H, P, Q rank them.
        const std::vector<HandshapeMatch> plain = matcher.nearest(without.controls, 3);
        EXPECT_EQ(plain[0].name, std::string(pair[0]));
        const HandshapeMatcher old(model(), testing::libraryHandshapes());
        const std::vector<HandshapeMatch> before = old.nearest(without.controls, 3);
        ASSERT_EQ(before.size(), plain.size());
        for (std::size_t k = 0; k < plain.size(); ++k) {
          EXPECT_EQ(before[k].name, plain[k].name);
          EXPECT_EQ(before[k].distance_mm, plain[k].distance_mm);
        }
      }
  }
}

// With σ = 5 mm of noise on every hand landmark (the noisy set of
// docs/fitting.md, "Measured") and an exact arm, the wrist angles inherit the
// fitted palm's rotation error. Bounds on the 95th percentile of the error
// over every angle, degrees, and on the median (measured: docs/fitting.md,
// "Orientation from the arm").
constexpr double kNoisyWristP95Deg = 8.0;
constexpr double kNoisyWristMedianDeg = 3.0;

TEST(Fitter, NoisyLandmarksGiveTheWristAnglesWithinAFewDegrees) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> flex(-40, 40), dev(-20, 15), rot(-60, 60);
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  const Fitter fitter(model(), FitOptions{});
  std::vector<double> errors;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    testing::SyntheticHand h = testing::syntheticHand(model(), shapes[i].controls, rng);
    WristAngles w;
    w.flexion = flex(rng);
    w.deviation = dev(rng);
    w.forearm_rotation = rot(rng);
    ObservedLandmarks o = testing::observe(h, 5.0, rng);
    o.arm = armFor(h.root, Side::Right, w, 90, signerFromCamera());
    const HandFit fit = fitter.fit(o);
    ASSERT_TRUE(fit.arm.has_value());
    ASSERT_TRUE(fit.arm->forearm_rotation_known);
    errors.push_back(std::abs(fit.arm->unclamped.flexion - w.flexion));
    errors.push_back(std::abs(fit.arm->unclamped.deviation - w.deviation));
    errors.push_back(std::abs(fit.arm->unclamped.forearm_rotation - w.forearm_rotation));
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const double p95 = errors[errors.size() * 95 / 100];
  std::printf("wrist angles, sigma 5 mm: median error %.2f, p95 %.2f, max %.2f degrees (%zu)\n",
              median, p95, errors.back(), errors.size());
  EXPECT_LT(median, kNoisyWristMedianDeg);
  EXPECT_LT(p95, kNoisyWristP95Deg);
}

TEST(HandshapeMatcher, OrientationPicksWithinAGroupAndLeavesOthersAlone) {
  const std::vector<NamedHandshape> shapes = candidatesWithOrientations();
  const HandshapeMatcher matcher(model(), shapes);
  const HandshapeControls b = entry("b").handshape.controls;
  // B has no oriented partner: any orientation ranks it the same.
  const HandOrientation h = entry("h").handshape.orientation.value();
  const std::vector<HandshapeMatch> plain = matcher.nearest(b, 5);
  const std::vector<HandshapeMatch> turned = matcher.nearest(b, 5, h, Side::Right);
  ASSERT_EQ(plain.size(), turned.size());
  EXPECT_EQ(plain[0].name, "b");
  EXPECT_EQ(turned[0].name, "b");
  EXPECT_FALSE(turned[0].orientation_deg.has_value());
  // U and H: the fingers turn from up to left and the palm from forward to
  // back (docs/handshapes.md), a half turn about the up-left diagonal.
  EXPECT_NEAR(orientationAngleDeg(HandOrientation{}, h), 180.0, 1e-6);
  EXPECT_EQ(orientationAngleDeg(h, h), 0.0);
  // The distance the reading uses: fingers 90° apart, palms 180°.
  EXPECT_NEAR(orientationDistanceDeg(HandOrientation{}, h), 90.0 + kPalmWeight * 180.0, 1e-6);
  // A U with the palm toward the signer (fingers up, palm back) is still U:
  // its fingers are 90° from H's, its palm 180° from U's (a quarter: 45°).
  HandOrientation u_back;
  u_back.palm = -Vec3::UnitZ();
  EXPECT_LT(orientationDistanceDeg(u_back, HandOrientation{}), orientationDistanceDeg(u_back, h));
  EXPECT_GT(orientationAngleDeg(u_back, HandOrientation{}), orientationAngleDeg(u_back, h));
  const HandshapeControls u = entry("u").handshape.controls;
  EXPECT_EQ(matcher.nearest(u, 1, u_back, Side::Right)[0].name, "u");
  EXPECT_EQ(matcher.nearest(u, 1, h, Side::Right)[0].name, "h");
  // A left hand's H points to the signer's right.
  EXPECT_EQ(matcher.nearest(u, 1, mirroredOrientation(h), Side::Left)[0].name, "h");
  EXPECT_EQ(matcher.nearest(u, 1, u_back, Side::Left)[0].name, "u");
}

// The real .pose files (MediaPipe Holistic, right hand): with the arm the
// hand's controls do not change, and the wrist angles are mostly within the
// anatomical ranges (figures in docs/fitting.md, "Orientation from the arm").
// Most: at least this share of the frames with an elbow read within the
// limits; MediaPipe Pose's depth of the elbow is coarse, and the measured
// share is far above it.
constexpr double kMinShareWithinLimits = 0.6;

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Fitter, RealPoseFilesGiveWristAnglesWithinTheAnatomicalRanges) {
  const std::string first =
      testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "pose-format/mediapipe.pose");
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(first);
  HandPose rest;
  poseFromControls(model(), HandshapeControls{}, rest);
  const double palm_mm = (rest.landmarks[9] - rest.landmarks[0]).norm();
  std::printf("model palm %.1f mm = %.3f hand lengths\n", palm_mm, palm_mm / model().handLength());
  using Depth = PoseHandOptions::ArmDepth;
  // The default reading (asserted), the arm's proportions 20% shorter and
  // longer, and MediaPipe Pose's own z (for the record).
  struct Reading {
    const char* name;
    Depth depth;
    double proportion;
  };
  const std::vector<Reading> readings = {{"lengths", Depth::Lengths, 1.0},
                                         {"lengths x0.8", Depth::Lengths, 0.8},
                                         {"lengths x1.2", Depth::Lengths, 1.2},
                                         {"stored", Depth::Stored, 1.0}};
  for (const Reading& reading : readings)
    for (const char* file_name : {"mediapipe.pose", "mediapipe_long.pose"}) {
      const Depth depth = reading.depth;
      SCOPED_TRACE(file_name);
      const Result<PoseFile> file = readPoseFile(
          testing::externalFile(HANDSHAPE_EXTERNAL_DIR, std::string("pose-format/") + file_name));
      ASSERT_TRUE(file.ok()) << file.error();
      PoseHandOptions read;
      read.arm_depth = depth;
      read.forearm_per_palm *= reading.proportion;
      read.upper_arm_per_palm *= reading.proportion;
      const Result<LandmarkSequence> hand = poseHandLandmarks(file.value(), Side::Right, read);
      ASSERT_TRUE(hand.ok()) << hand.error();
      const Result<ImageHandScale> scale = imageHandScale(hand.value(), palm_mm);
      ASSERT_TRUE(scale.ok());
      const LandmarkSequence mm = scaledToWorldMetres(hand.value(), scale.value().mm_per_unit);
      const std::vector<ObservedLandmarks> with = observedLandmarks(mm, true);
      const std::vector<ObservedLandmarks> without = observedLandmarks(mm, false);
      FitOptions options = FitOptions::mediaPipe();
      options.side = Side::Right;
      const Fitter fitter(model(), options);
      const std::vector<HandFit> a = fitSequence(fitter, with);
      const std::vector<HandFit> b = fitSequence(fitter, without);
      std::size_t arms = 0, clamped = 0, rotation_known = 0, shoulders = 0;
      std::vector<double> flexion, deviation, rotation;
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].controls, b[i].controls) << "frame " << i;
        if (!a[i].arm) continue;
        ++arms;
        if (a[i].arm->clamped) ++clamped;
        if (a[i].arm->signer_frame == SignerFrameSource::Shoulders) ++shoulders;
        flexion.push_back(a[i].arm->unclamped.flexion);
        deviation.push_back(a[i].arm->unclamped.deviation);
        if (a[i].arm->forearm_rotation_known) {
          ++rotation_known;
          rotation.push_back(a[i].arm->unclamped.forearm_rotation);
        }
      }
      ASSERT_GT(arms, 0u);
      const double within = 1.0 - static_cast<double>(clamped) / static_cast<double>(arms);
      std::printf(
          "%s depth, %s: %zu frames with an arm, %zu clamped (%.1f%% within the limits), signer's "
          "frame "
          "from the shoulders in %zu, rotation known in %zu; median flexion %.1f, deviation %.1f, "
          "forearm rotation %.1f degrees\n",
          reading.name, file_name, arms, clamped, 100.0 * within, shoulders, rotation_known,
          medianOf(flexion), medianOf(deviation), medianOf(rotation));
      // The other readings are measured only for the record.
      if (depth == Depth::Lengths && reading.proportion == 1.0) {
        EXPECT_GE(within, kMinShareWithinLimits);
      }
    }
}

}  // namespace
}  // namespace handshape
