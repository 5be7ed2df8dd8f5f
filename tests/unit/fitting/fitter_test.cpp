// The fitter on synthetic data: recovery without noise, accuracy with noise,
// missing landmarks, outliers, left hands, warm starts, MediaPipe-like
// skeletons, options and reports.

#include "handshape/fitting/fitter.h"

#include "handshape/formats/landmarks.h"

#include <gtest/gtest.h>

#include "support/external_data.h"
#include "support/tolerances.h"
#include "synthetic.h"
#include <algorithm>
#include <cmath>
#include <random>
#include <span>

namespace handshape {
namespace {

using testing::kLengthMm;
using testing::SyntheticHand;

const HandModel& model() { return HandModel::standard(); }

// The criteria (docs/fitting.md, "Measured").
constexpr double kRecoveryDeg = 1.0;         // noise-free control recovery
constexpr double kNoisyMedianErrorMm = 4.0;  // σ = 5 mm: median joint-centre error
constexpr double kNoiseSigmaMm = 5.0;
// Mean solver iterations per noisy cold fit. Library shapes put many controls
// on a limit (hooks at 0, a thumb MCP at 55). With Ceres' bounds alone (and
// Levenberg-Marquardt) this set took 17.8; with the bounds as an active set
// and dogleg 12.0; ending a solve after four rejected steps in a row, 9.5
// (docs/fitting.md, "Solver").
constexpr double kNoisyMeanIterations = 10.5;
// Mean solver iterations per warm frame of a fingerspelling-like sequence
// (σ = 5 mm, WarmFramesDoNotCrawlAtTheCorrelationsKinks): 11.8 before a
// solve ended after four rejected steps in a row, 9.8 since.
constexpr double kWarmMeanIterations = 11.0;
// How much worse the warm fits of that sequence may be than cold fits of the
// same frames, median joint-centre error: warm starts and the early ends of
// solves must not cost accuracy. The sequence's content follows the library
// (its first 16 shapes), so an absolute bound would move with the library:
// with the rounded D in it, cold fits of these frames give 4.08 mm and warm ones
// 4.13 mm.
constexpr double kWarmAgainstColdMm = 0.1;

// How close the MediaPipe palm offsets measured on half the real recording
// must come to the shipped ones (measured on all of it), mm at 190 mm: the
// halves show different letters, and a palm landmark's per-frame spread is
// 2-4 mm (docs/fitting.md, "Where MediaPipe puts the palm").
constexpr double kShippedOffsetAgreementMm = 3.0;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Distances between fitted and true world landmarks, mm.
std::vector<double> landmarkErrors(const HandFit& fit, const SyntheticHand& truth) {
  const std::array<Vec3, kLandmarkCount> fitted = fit.landmarks(model(), truth.side);
  std::vector<double> e;
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    e.push_back((fitted[i] - truth.landmarks[i]).norm());
  return e;
}

// A fingertip, not a joint centre (model-spec §2: in MediaPipe's order every
// fourth landmark after the wrist is a tip).
bool isTip(std::size_t landmark) { return landmark > 0 && landmark % 4 == 0; }

// Controls that 21 landmarks determine are recovered to `tol` degrees. Where
// they do not determine a control, the test checks what they do determine:
// - bend beyond 90 with hook >= bend - 90: the MCP is at 90 and the PIP is the
//   hook's, so any bend in [90, 90 + hook] poses the same hand (§4);
// - spread of a finger bent ~90 at the MCP and straight beyond: the spread
//   then turns the finger about its own axis.
void expectControlsRecovered(const HandshapeControls& fit, const HandshapeControls& truth,
                             double tol, const std::string& label) {
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<Control>(i);
    EXPECT_NEAR(get(fit, c), get(truth, c), tol) << label << " " << name(c);
  }
  for (Finger f : kFingers) {
    const FingerControls& a = fit.finger(f);
    const FingerControls& b = truth.finger(f);
    const std::string what = label + " " + std::string(name(f));
    EXPECT_NEAR(a.hook, b.hook, tol) << what << ".hook";
    if (b.bend > 90 - tol && b.hook >= b.bend - 90) {
      EXPECT_GE(a.bend, 90 - tol) << what << ".bend (hidden by the hook)";
      EXPECT_LE(a.bend, 90 + a.hook + tol) << what << ".bend (hidden by the hook)";
    } else {
      EXPECT_NEAR(a.bend, b.bend, tol) << what << ".bend";
    }
    const double pip = std::max(std::clamp(b.bend - 90, 0.0, 120.0), b.hook);
    const bool spread_hidden = b.bend > 80 && pip < 10;
    if (!spread_hidden) {
      EXPECT_NEAR(a.spread, b.spread, tol) << what << ".spread";
    }
  }
}

TEST(FitOptions, DefaultsAreValidAndBadValuesAreNamed) {
  std::string why;
  EXPECT_TRUE(FitOptions{}.isValid(&why)) << why;
  auto rejects = [](FitOptions o, const std::string& field) {
    std::string reason;
    EXPECT_FALSE(o.isValid(&reason)) << field;
    EXPECT_NE(reason.find(field), std::string::npos) << reason;
  };
  FitOptions o;
  o.huber_scale_mm = -1;
  rejects(o, "huber_scale_mm");
  o = {};
  o.min_hand_length_mm = 0;
  rejects(o, "min_hand_length_mm");
  o = {};
  o.max_hand_length_mm = o.min_hand_length_mm;
  rejects(o, "max_hand_length_mm");
  o = {};
  o.max_iterations = 0;
  rejects(o, "max_iterations");
  o = {};
  o.function_tolerance = std::nan("");
  rejects(o, "function_tolerance");
  o = {};
  o.min_landmarks = 2;
  rejects(o, "min_landmarks");
  o = {};
  o.proximal_bone_weight = 1.5;
  rejects(o, "proximal_bone_weight");
  EXPECT_TRUE(FitOptions::mediaPipe().isValid(&why)) << why;
  o = {};
  o.cold_restart_rms_mm = -3;
  rejects(o, "cold_restart_rms_mm");
  EXPECT_FALSE(o.isValid(nullptr));  // null `why` is allowed
}

TEST(Fitter, RecoversNamedHandshapesWithoutNoise) {
  std::mt19937 rng(21);
  const Fitter fitter(model());
  for (const NamedHandshape& shape : testing::libraryHandshapes()) {
    for (int k = 0; k < 2; ++k) {
      const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
      const HandFit fit = fitter.fit(testing::observe(truth, 0, rng));
      ASSERT_EQ(fit.report.termination, FitTermination::Converged)
          << shape.name << ": " << fit.report.message;
      expectControlsRecovered(fit.controls, truth.controls, kRecoveryDeg, shape.name);
      EXPECT_NEAR(fit.scale, truth.scale, 1e-4) << shape.name;
      EXPECT_LT(fit.report.percentileResidualMm(1.0), 0.05) << shape.name;
    }
  }
}

TEST(Fitter, RecoversRandomControlsWithoutNoise) {
  std::mt19937 rng(22);
  const Fitter fitter(model());
  int converged_to_truth = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    const SyntheticHand truth =
        testing::syntheticHand(model(), testing::randomControls(rng, model().limits()), rng);
    const HandFit fit = fitter.fit(testing::observe(truth, 0, rng));
    ASSERT_TRUE(fit.report.usable()) << fit.report.message;
    expectControlsRecovered(
        fit.controls, truth.controls, kRecoveryDeg,
        "trial " + std::to_string(trial) + " (" + fit.report.briefReport() + ")");
    if (fit.report.percentileResidualMm(1.0) < 0.05) ++converged_to_truth;
  }
  EXPECT_EQ(converged_to_truth, trials);
}

TEST(Fitter, MedianJointCentreErrorWithFiveMillimetreNoise) {
  // The measure: joint centres, i.e. the 16 landmarks that are not
  // fingertips (model-spec §2: "a tip is the distal end of the distal
  // phalanx"). All 21 are reported too; docs/fitting.md quotes both.
  std::mt19937 rng(23);
  const Fitter fitter(model());
  std::vector<double> joints, all;
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  for (int k = 0; k < 4; ++k)
    for (const NamedHandshape& shape : shapes) {
      const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
      const HandFit fit = fitter.fit(testing::observe(truth, kNoiseSigmaMm, rng));
      ASSERT_TRUE(fit.report.usable()) << fit.report.message;
      const std::vector<double> e = landmarkErrors(fit, truth);
      for (std::size_t i = 0; i < e.size(); ++i) {
        all.push_back(e[i]);
        if (!isTip(i)) joints.push_back(e[i]);
      }
    }
  const double med = median(joints);
  RecordProperty("median_joint_centre_error_mm", std::to_string(med));
  RecordProperty("median_landmark_error_mm", std::to_string(median(all)));
  EXPECT_LE(med, kNoisyMedianErrorMm);
  // Every landmark, tips included, must still beat the raw observations
  // (median |noise| = 1.54 σ = 7.7 mm) by a wide margin.
  EXPECT_LT(median(all), 0.6 * 1.54 * kNoiseSigmaMm);
}

TEST(Fitter, ControlsOnTheirLimitsDoNotSlowTheFit) {
  // The same frames as the noise test. Ceres clamps a step that leaves the
  // bounds but judges it by the unclamped step's predicted decrease, so a
  // control pressing on its limit used to shrink the trust region and make
  // the other controls crawl (fitter.cpp, "active set").
  std::mt19937 rng(23);
  const Fitter fitter(model());
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  double iterations = 0;
  int fits = 0, at_limit = 0;
  const JointLimits& limits = model().limits();
  for (int k = 0; k < 4; ++k)
    for (const NamedHandshape& shape : shapes) {
      const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
      const HandFit fit = fitter.fit(testing::observe(truth, kNoiseSigmaMm, rng));
      ASSERT_TRUE(fit.report.usable()) << fit.report.message;
      iterations += fit.report.iterations;
      ++fits;
      for (int c = 0; c < kControlCount; ++c) {
        const auto id = static_cast<Control>(c);
        const double v = get(fit.controls, id);
        const RangeDeg r = controlRange(limits, id);
        EXPECT_TRUE(v >= r.min && v <= r.max) << shape.name << " " << name(id) << " = " << v;
        if (v == r.min || v == r.max) ++at_limit;
      }
    }
  const double mean = iterations / fits;
  RecordProperty("mean_iterations", std::to_string(mean));
  RecordProperty("controls_at_a_limit", std::to_string(at_limit));
  EXPECT_GT(at_limit, fits) << "the set should exercise the bounds";
  EXPECT_LE(mean, kNoisyMeanIterations);
}

TEST(Fitter, WarmFramesDoNotCrawlAtTheCorrelationsKinks) {
  // Library shapes morphing into each other put fingers on the kinks of
  // MCP = min(bend, 90) and PIP = max(bend - 90, hook), where the solver's
  // quadratic model is one-sided and step after step is rejected; the fit
  // ends such a solve instead of halving the trust region until the steps no
  // longer cross the kink (fitter.cpp, EndSolveEarly). Accuracy must not
  // suffer for it: the warm fits are compared with cold fits of the same
  // frames.
  std::mt19937 rng(37);
  const std::vector<SyntheticHand> truths =
      testing::morphingHands(model(), testing::libraryHandshapes(), 120, rng);
  std::vector<ObservedLandmarks> frames;
  for (const SyntheticHand& h : truths) frames.push_back(testing::observe(h, kNoiseSigmaMm, rng));
  const Fitter fitter(model());
  const std::vector<HandFit> fits = fitSequence(fitter, frames);
  double iterations = 0;
  std::vector<double> joints, cold_joints;
  for (std::size_t i = 1; i < fits.size(); ++i) {
    ASSERT_TRUE(fits[i].report.usable()) << "frame " << i << ": " << fits[i].report.message;
    // The report says why the fit stopped in its own terms, not in the
    // callback's.
    EXPECT_EQ(fits[i].report.message.find("callback"), std::string::npos)
        << "frame " << i << ": " << fits[i].report.message;
    iterations += fits[i].report.iterations;
    const std::vector<double> e = landmarkErrors(fits[i], truths[i]);
    const std::vector<double> e_cold = landmarkErrors(fitter.fit(frames[i]), truths[i]);
    for (std::size_t l = 0; l < e.size(); ++l) {
      if (isTip(l)) continue;
      joints.push_back(e[l]);
      cold_joints.push_back(e_cold[l]);
    }
  }
  const double mean = iterations / static_cast<double>(fits.size() - 1);
  RecordProperty("mean_iterations", std::to_string(mean));
  RecordProperty("median_joint_centre_error_mm", std::to_string(median(joints)));
  RecordProperty("cold_median_joint_centre_error_mm", std::to_string(median(cold_joints)));
  EXPECT_LE(mean, kWarmMeanIterations);
  EXPECT_LE(median(joints), median(cold_joints) + kWarmAgainstColdMm);
}

TEST(Fitter, MissingLandmarksAreIgnoredAndReportedAsMissing) {
  std::mt19937 rng(24);
  const Fitter fitter(model());
  for (const NamedHandshape& shape : testing::libraryHandshapes()) {
    const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
    ObservedLandmarks obs = testing::observe(truth, 0, rng);
    // Mid-finger landmarks: the rest of each finger, with its correlations,
    // still determines it. (Not the thumb: with its IP missing, its MCP and
    // IP are a two-link chain that reaches the tip two ways.)
    for (Landmark l : {Landmark::IndexDip, Landmark::MiddlePip, Landmark::RingDip}) {
      obs.weights[index(l)] = 0;
      obs.positions_mm[index(l)] = Vec3(1e6, -1e6, 1e6);  // garbage: must be ignored
    }
    const HandFit fit = fitter.fit(obs);
    ASSERT_TRUE(fit.report.usable()) << shape.name << ": " << fit.report.message;
    EXPECT_FALSE(fit.report.residual_mm[index(Landmark::MiddlePip)].has_value());
    EXPECT_TRUE(fit.report.residual_mm[index(Landmark::MiddleDip)].has_value());
    // M, N and E (fingers draped over or curled onto the thumb) with these
    // three landmarks gone converge to another minimum on noise-free input:
    // the solver is local. M and N end within 5 mm RMS; E, whose thumb lies
    // under the fingertips since the rest twist was measured (docs/model.md),
    // at 9.9 mm. Recorded in docs/fitting.md.
    if (shape.name == "m" || shape.name == "n") {
      EXPECT_LT(fit.report.rmsResidualMm(), 5.0) << shape.name;
      continue;
    }
    if (shape.name == "e") {
      EXPECT_LT(fit.report.rmsResidualMm(), 12.0) << shape.name;
      continue;
    }
    expectControlsRecovered(fit.controls, truth.controls, kRecoveryDeg,
                            shape.name + " (3 missing)");
    // The missing landmarks themselves come out where they are.
    const std::vector<double> e = landmarkErrors(fit, truth);
    EXPECT_LT(e[index(Landmark::MiddlePip)], 0.5) << shape.name;
  }
}

TEST(Fitter, TooFewLandmarksIsReportedAndKeepsTheWarmStart) {
  std::mt19937 rng(25);
  const Fitter fitter(model());
  const SyntheticHand truth = testing::syntheticHand(model(), HandshapeControls{}, rng);
  const HandFit good = fitter.fit(testing::observe(truth, 0, rng));
  ASSERT_TRUE(good.report.usable());
  ObservedLandmarks few = testing::observe(truth, 0, rng);
  few.weights.fill(0);
  for (Landmark l : {Landmark::Wrist, Landmark::IndexMcp, Landmark::IndexTip, Landmark::PinkyTip})
    few.weights[index(l)] = 1;
  const HandFit none = fitter.fit(few, &good);
  EXPECT_EQ(none.report.termination, FitTermination::InsufficientLandmarks);
  EXPECT_FALSE(none.report.usable());
  EXPECT_NE(none.report.message.find("4 landmarks"), std::string::npos) << none.report.message;
  EXPECT_EQ(none.controls, good.controls);
  // Enough landmarks but only two on the palm: the pose cannot be fixed.
  ObservedLandmarks no_palm = testing::observe(truth, 0, rng);
  for (int l : {1, 5, 9, 13}) no_palm.weights[static_cast<std::size_t>(l)] = 0;
  EXPECT_EQ(fitter.fit(no_palm).report.termination, FitTermination::InsufficientLandmarks);
}

TEST(Fitter, OutliersBarelyMoveTheRobustFit) {
  std::mt19937 rng(26);
  FitOptions least_squares;
  least_squares.huber_scale_mm = 0;
  const Fitter robust(model()), plain(model(), least_squares);
  std::vector<double> robust_errors, plain_errors;
  const std::array<Landmark, 2> outliers = {Landmark::IndexTip, Landmark::RingPip};
  for (const NamedHandshape& shape : testing::libraryHandshapes()) {
    const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
    ObservedLandmarks obs = testing::observe(truth, 1.0, rng);
    for (Landmark l : outliers) obs.positions_mm[index(l)] += Vec3(60, -50, 40);  // ~90 mm off
    for (const auto& [fitter, errors] :
         {std::pair{&robust, &robust_errors}, {&plain, &plain_errors}}) {
      const HandFit fit = fitter->fit(obs);
      ASSERT_TRUE(fit.report.usable());
      const std::vector<double> e = landmarkErrors(fit, truth);
      for (std::size_t i = 0; i < e.size(); ++i)
        if (i != index(outliers[0]) && i != index(outliers[1])) errors->push_back(e[i]);
    }
  }
  const double robust_p90 = [&] {
    std::sort(robust_errors.begin(), robust_errors.end());
    return robust_errors[robust_errors.size() * 9 / 10];
  }();
  const double plain_p90 = [&] {
    std::sort(plain_errors.begin(), plain_errors.end());
    return plain_errors[plain_errors.size() * 9 / 10];
  }();
  RecordProperty("robust_median_mm", std::to_string(median(robust_errors)));
  RecordProperty("least_squares_median_mm", std::to_string(median(plain_errors)));
  EXPECT_LT(median(robust_errors), 2.5);
  EXPECT_LT(robust_p90, 0.6 * plain_p90)
      << "robust p90 " << robust_p90 << " mm, plain " << plain_p90;
}

TEST(Fitter, FitsLeftHands) {
  std::mt19937 rng(27);
  FitOptions options;
  options.side = Side::Left;
  const Fitter fitter(model(), options);
  for (const NamedHandshape& shape : testing::libraryHandshapes()) {
    const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng, Side::Left);
    const HandFit fit = fitter.fit(testing::observe(truth, 0, rng));
    ASSERT_EQ(fit.report.termination, FitTermination::Converged) << shape.name;
    expectControlsRecovered(fit.controls, truth.controls, kRecoveryDeg, "left " + shape.name);
    EXPECT_NEAR(fit.root.rotation.determinant(), 1.0, 1e-9);
    EXPECT_LT((fit.root.rotation - truth.root.rotation).norm(), 1e-4) << shape.name;
  }
}

TEST(Fitter, WarmStartsFollowASequence) {
  // 30 frames: "5" closing into "s" while the hand turns and moves.
  std::mt19937 rng(28);
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  auto find = [&](const std::string& n) {
    return std::find_if(shapes.begin(), shapes.end(),
                        [&](const NamedHandshape& s) { return s.name == n; })
        ->controls;
  };
  const HandshapeControls from = find("5"), to = find("s");
  const SyntheticHand start = testing::syntheticHand(model(), from, rng);
  std::vector<SyntheticHand> truths;
  std::vector<ObservedLandmarks> frames;
  for (int i = 0; i < 30; ++i) {
    const double u = i / 29.0;
    SyntheticHand h = start;
    h.controls = testing::blend(from, to, u);
    h.root.rotation =
        start.root.rotation * Eigen::AngleAxisd(0.6 * u, Vec3::UnitZ()).toRotationMatrix();
    h.root.translation += Vec3(100 * u, 0, -50 * u);
    testing::updateLandmarks(model(), h);
    truths.push_back(h);
    frames.push_back(testing::observe(h, 0, rng));
  }
  const Fitter fitter(model());
  std::size_t progress_calls = 0;
  const std::vector<HandFit> warm =
      fitSequence(fitter, frames, [&](std::size_t done, std::size_t total) {
        EXPECT_EQ(done, ++progress_calls);
        EXPECT_EQ(total, frames.size());
      });
  ASSERT_EQ(warm.size(), frames.size());
  EXPECT_EQ(progress_calls, frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(warm[i].report.usable());
    EXPECT_EQ(warm[i].report.start == FitStart::Cold, i == 0);
    expectControlsRecovered(warm[i].controls, truths[i].controls, kRecoveryDeg,
                            "frame " + std::to_string(i));
  }
}

TEST(Fitter, WarmStartsFollowAFingerAcrossTheBendHookKink) {
  // Every finger goes from the hook's side of PIP = max(bend - 90, hook)
  // (bend 90, hook 60: PIP 60, DIP 40) to the bend's side (bend 150, hook 10:
  // PIP 60, DIP 6.7), crossing the kink mid-sequence, where the cost is flat
  // in bend. Each frame is warm-started from the last; every one must be
  // found again, without noise and with σ = 1 mm.
  for (const double sigma : {0.0, 1.0}) {
    std::mt19937 rng(31);
    HandshapeControls from, to;
    for (Finger f : kFingers) {
      from.finger(f) = {0.0, 90.0, 60.0};
      to.finger(f) = {0.0, 150.0, 10.0};
    }
    const SyntheticHand start = testing::syntheticHand(model(), from, rng);
    std::vector<SyntheticHand> truths;
    std::vector<ObservedLandmarks> frames;
    for (int i = 0; i < 24; ++i) {
      const double u = i / 23.0;
      SyntheticHand h = start;
      h.controls = testing::blend(from, to, u);
      testing::updateLandmarks(model(), h);
      truths.push_back(h);
      frames.push_back(testing::observe(h, sigma, rng));
    }
    const std::vector<HandFit> warm = fitSequence(Fitter(model()), frames);
    const JointLimits& limits = model().limits();
    for (std::size_t i = 0; i < frames.size(); ++i) {
      ASSERT_TRUE(warm[i].report.usable());
      const std::string what = "frame " + std::to_string(i) + " σ " + std::to_string(sigma);
      if (sigma == 0) {
        // The joint angles the landmarks determine: PIP and DIP. On the wrong
        // side of the kink the fit keeps DIP = 2/3 PIP, 40° where the truth
        // ends at 6.7°.
        for (Finger f : kFingers) {
          const FingerJoints a = fingerJoints(limits, warm[i].controls.finger(f));
          const FingerJoints b = fingerJoints(limits, truths[i].controls.finger(f));
          EXPECT_NEAR(toDegrees(a.pip), toDegrees(b.pip), kRecoveryDeg) << what << " PIP";
          EXPECT_NEAR(toDegrees(a.dip), toDegrees(b.dip), kRecoveryDeg) << what << " DIP";
        }
        continue;
      }
      // With noise the angles scatter by several degrees, but the truth is a
      // feasible pose: a fit that found the right branch costs no more than
      // the truth does (½ Σ |observed - true|², all inside the Huber knee).
      double truth_cost = 0;
      for (std::size_t l = 0; l < kLandmarkCount; ++l)
        truth_cost += 0.5 * (frames[i].positions_mm[l] - truths[i].landmarks[l]).squaredNorm();
      EXPECT_LE(warm[i].report.final_cost, truth_cost)
          << what << ": " << warm[i].report.briefReport();
    }
  }
}

TEST(Fitter, BoneDirectionsIgnoreAMediaPipeLikeSkeleton) {
  // MediaPipe's knuckles sit wider than the MCP centres and its phalanges have
  // other proportions (docs/fitting.md). Distort joint-centre landmarks that
  // way: MCPs 4 mm further from the middle finger, proximal bones 12% short,
  // middle bones 10% long, distal 15% long. Bone directions are unchanged, so
  // BoneDirections must still recover the joint angles; Positions cannot.
  std::mt19937 rng(29);
  FitOptions bones;
  bones.residual = FitResidual::BoneDirections;
  const Fitter by_bones(model(), bones), by_positions(model());
  double bones_worst = 0, positions_worst = 0;
  for (const NamedHandshape& shape : testing::libraryHandshapes()) {
    const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng);
    std::array<Vec3, kLandmarkCount> d = truth.landmarks;
    const Mat3& r = truth.root.rotation;
    for (Finger f : kFingers) {
      const std::size_t l0 = index(mcpLandmark(f));
      const double side = f == Finger::Index ? 1.0 : (f == Finger::Middle ? 0.0 : -1.0);
      std::array<Vec3, 4> bone_start = {truth.landmarks[l0], truth.landmarks[l0 + 1],
                                        truth.landmarks[l0 + 2], truth.landmarks[l0 + 3]};
      d[l0] = truth.landmarks[l0] + r * Vec3(0, 4.0 * side, 0);
      const std::array<double, 3> stretch = {0.88, 1.10, 1.15};
      for (std::size_t k = 1; k < 4; ++k)
        d[l0 + k] = d[l0 + k - 1] + stretch[k - 1] * (bone_start[k] - bone_start[k - 1]);
    }
    const ObservedLandmarks obs = ObservedLandmarks::allPresent(d);
    const HandFit a = by_bones.fit(obs), b = by_positions.fit(obs);
    ASSERT_TRUE(a.report.usable() && b.report.usable()) << shape.name;
    for (Finger f : kFingers) {
      const FingerJoints ja = fingerJoints(model().limits(), a.controls.finger(f));
      const FingerJoints jb = fingerJoints(model().limits(), b.controls.finger(f));
      const FingerJoints jt = fingerJoints(model().limits(), truth.controls.finger(f));
      for (auto [fit_value, worst] : {std::pair{&ja, &bones_worst}, {&jb, &positions_worst}})
        for (double e :
             {fit_value->mcp_bend - jt.mcp_bend, fit_value->pip - jt.pip, fit_value->dip - jt.dip})
          *worst = std::max(*worst, std::abs(toDegrees(e)));
    }
  }
  RecordProperty("bone_directions_worst_deg", std::to_string(bones_worst));
  RecordProperty("positions_worst_deg", std::to_string(positions_worst));
  EXPECT_LT(bones_worst, 3.0);
  EXPECT_GT(positions_worst, 2 * bones_worst);
}

// A tracker's palm landmarks shifted off the joint centres by FitOptions'
// offsets: the fit that knows them explains the frame exactly and recovers
// the controls, for both hands; the fit that does not cannot.
TEST(Fitter, PalmOffsetsExplainATrackersPalm) {
  std::mt19937 rng(31);
  for (Side side : {Side::Right, Side::Left}) {
    FitOptions knowing;
    knowing.side = side;
    knowing.palm_landmark_offset_per_hl = FitOptions::mediaPipe().palm_landmark_offset_per_hl;
    FitOptions unaware = knowing;
    unaware.palm_landmark_offset_per_hl = FitOptions{}.palm_landmark_offset_per_hl;
    const Fitter with_offsets(model(), knowing), without(model(), unaware);
    double unaware_worst_p95 = 0;
    for (const NamedHandshape& shape : testing::libraryHandshapes()) {
      const SyntheticHand truth = testing::syntheticHand(model(), shape.controls, rng, side);
      ObservedLandmarks obs = ObservedLandmarks::allPresent(truth.landmarks);
      const std::array<int, 6> palm = {0, 1, 5, 9, 13, 17};
      for (std::size_t i = 0; i < palm.size(); ++i) {
        Vec3 offset = knowing.palm_landmark_offset_per_hl[i] * model().handLength();
        // Stated for the right hand; the left's palm frame is mirrored in y
        // (docs/conventions.md, "Left hand").
        if (side == Side::Left) offset.y() = -offset.y();
        obs.positions_mm[static_cast<std::size_t>(palm[i])] +=
            truth.root.rotation * (truth.scale * offset);
      }
      const HandFit fit = with_offsets.fit(obs);
      ASSERT_EQ(fit.report.termination, FitTermination::Converged) << shape.name;
      EXPECT_LT(fit.report.percentileResidualMm(1.0), 0.01) << shape.name;
      expectControlsRecovered(fit.controls, truth.controls, kRecoveryDeg, shape.name);
      unaware_worst_p95 =
          std::max(unaware_worst_p95, without.fit(obs).report.percentileResidualMm(0.95));
    }
    // The offsets are 3-8 mm at this size; unexplained they must show.
    EXPECT_GT(unaware_worst_p95, 2.0) << name(side);
  }
}

// MediaPipe's palm offsets measured on one half of the real recording
// explain the other half's palm better than joint centres do: the offsets
// are the tracker's, not one stretch of video's (docs/fitting.md, "Where
// MediaPipe puts the palm").
TEST(Fitter, PalmOffsetsMeasuredOnHalfTheRecordingHoldOnTheOtherHalf) {
  const std::string file =
      testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "tfjs-asl-hand/asl_hand_3d.full.json");
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(file);
  Result<LandmarkSequence> read = readLandmarksFile(file);
  ASSERT_TRUE(read) << read.error();
  std::vector<ObservedLandmarks> frames;
  for (const LandmarkFrame& f : read.value().frames) {
    ObservedLandmarks o;
    for (std::size_t i = 0; i < kLandmarkCount; ++i) {
      o.weights[i] = f.present[i] ? 1.0 : 0.0;
      o.positions_mm[i] = 1000.0 * f.points[i];  // world metres
    }
    frames.push_back(o);
  }
  const std::size_t half = frames.size() / 2;  // K, I, E, D | E, S, A
  const std::span<const ObservedLandmarks> first(frames.data(), half);
  const std::span<const ObservedLandmarks> second(frames.data() + half, frames.size() - half);
  FitOptions zero = FitOptions::mediaPipe();
  zero.palm_landmark_offset_per_hl = FitOptions{}.palm_landmark_offset_per_hl;
  FitOptions measured = zero;
  measured.palm_landmark_offset_per_hl = calibratePalmOffsets(model(), zero, first);
  // Median over the held-out frames of each frame's median palm residual.
  auto palmResidual = [&](const FitOptions& options) {
    const std::vector<HandFit> fits = fitSequence(Fitter(model(), options), second);
    std::vector<double> per_frame;
    for (const HandFit& fit : fits) {
      if (!fit.report.usable()) continue;
      std::vector<double> palm;
      for (int l : {0, 1, 5, 9, 13, 17})
        if (const auto r = fit.report.residual_mm[static_cast<std::size_t>(l)]) palm.push_back(*r);
      per_frame.push_back(median(palm));
    }
    return median(per_frame);
  };
  const double without = palmResidual(zero), with = palmResidual(measured);
  RecordProperty("held_out_palm_median_without_mm", std::to_string(without));
  RecordProperty("held_out_palm_median_with_mm", std::to_string(with));
  EXPECT_LT(with, 0.6 * without) << "without " << without << " mm, with " << with << " mm";
  // And the shipped table is near what this half measures (mm at 190 mm).
  const std::array<Vec3, 6>& shipped = FitOptions::mediaPipe().palm_landmark_offset_per_hl;
  for (std::size_t i = 0; i < shipped.size(); ++i)
    EXPECT_LT((measured.palm_landmark_offset_per_hl[i] - shipped[i]).norm() * model().handLength(),
              kShippedOffsetAgreementMm)
        << "palm landmark " << i;
}

TEST(FitReport, FieldsDescribeTheFit) {
  std::mt19937 rng(30);
  const Fitter fitter(model());
  const SyntheticHand truth =
      testing::syntheticHand(model(), testing::libraryHandshapes()[3].controls, rng);
  const ObservedLandmarks observed = testing::observe(truth, kNoiseSigmaMm, rng);
  const HandFit fit = fitter.fit(observed);
  const FitReport& r = fit.report;
  EXPECT_EQ(r.termination, FitTermination::Converged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.start, FitStart::Cold);
  EXPECT_GT(r.initial_cost, r.final_cost);
  EXPECT_GT(r.final_cost, 0);
  // Residuals are the distances between fitted and observed landmarks (the
  // default options add no palm offsets), and the noise keeps each above 0.
  const std::array<Vec3, kLandmarkCount> fitted = fit.landmarks(model(), Side::Right);
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    ASSERT_TRUE(r.residual_mm[i].has_value());
    EXPECT_NEAR(*r.residual_mm[i], (fitted[i] - observed.positions_mm[i]).norm(), kLengthMm)
        << kLandmarkNames[i];
    EXPECT_GT(*r.residual_mm[i], 0.0) << kLandmarkNames[i];
  }
  EXPECT_LE(r.medianResidualMm(), r.percentileResidualMm(0.95));
  EXPECT_LE(r.percentileResidualMm(0.95), r.percentileResidualMm(1.0));
  EXPECT_GT(r.rmsResidualMm(), 0);
  const std::string brief = r.briefReport();
  EXPECT_NE(brief.find("converged"), std::string::npos) << brief;
  EXPECT_NE(brief.find("cold"), std::string::npos) << brief;
  EXPECT_EQ(name(FitTermination::InsufficientLandmarks), "insufficient_landmarks");
  (void)fitted;
}

TEST(FitReport, ResidualsAreDistancesToTheObservations) {
  std::mt19937 rng(31);
  const Fitter fitter(model());
  const SyntheticHand truth =
      testing::syntheticHand(model(), testing::libraryHandshapes()[0].controls, rng);
  const ObservedLandmarks obs = testing::observe(truth, kNoiseSigmaMm, rng);
  const HandFit fit = fitter.fit(obs);
  const std::array<Vec3, kLandmarkCount> fitted = fit.landmarks(model(), Side::Right);
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    EXPECT_NEAR(*fit.report.residual_mm[i], (fitted[i] - obs.positions_mm[i]).norm(), 1e-9);
}

}  // namespace
}  // namespace handshape
