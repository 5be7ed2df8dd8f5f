#pragma once
// Fitting the 16 controls, the hand's rigid pose and its size to observed
// landmarks (docs/fitting.md). The solver is Ceres (trust region, dogleg,
// the bounds as an active set); the Jacobians come from automatic
// differentiation through the templated kinematics
// (fitting/templated_kinematics.h).
//
//   Fitter fitter(HandModel::standard(), options);
//   HandFit first = fitter.fit(frame0);              // cold start
//   HandFit next = fitter.fit(frame1, &first);       // warm start
//
// With arm points (ObservedLandmarks::arm, an elbow present) a fit also
// reads the wrist's angles and the hand's orientation in the signer's space
// off the fitted palm frame (fitting/arm.h; docs/fitting.md, "Orientation
// from the arm"); the hand's own fit does not change.
//
// A fit never fails silently: every HandFit carries a FitReport saying why the
// solver stopped, how far it got and how well each landmark is explained.

#include "handshape/controls/controls.h"
#include "handshape/core/math.h"
#include "handshape/fitting/arm.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace handshape {

namespace detail {
inline std::array<Vec3, kLandmarkCount> zeroPositions() {
  std::array<Vec3, kLandmarkCount> p;
  p.fill(Vec3::Zero());
  return p;
}
inline std::array<Vec3, 6> zeroPalmOffsets() {
  std::array<Vec3, 6> p;
  p.fill(Vec3::Zero());
  return p;
}
}  // namespace detail

/// One frame of observed landmarks, in MediaPipe order (model/digits.h), in
/// millimetres, in any right-handed world frame (camera, MediaPipe world
/// coordinates, ...). A weight scales the landmark's squared residual: 1 for
/// a normal observation, 0 for a missing one (its position is then ignored),
/// a detector's confidence in between.
struct ObservedLandmarks {
  std::array<Vec3, kLandmarkCount> positions_mm = detail::zeroPositions();
  std::array<double, kLandmarkCount> weights{};  ///< default: all missing
  /// The arm points of the hand's side, when a body tracker gives them
  /// (fitting/arm.h). They do not enter the hand's fit; with an elbow present
  /// the result gains HandFit::arm (docs/fitting.md, "Orientation from the
  /// arm"). nullopt: no arm, the result is the hand alone.
  std::optional<ObservedArm> arm{};

  /// All 21 landmarks present with weight 1.
  static ObservedLandmarks allPresent(const std::array<Vec3, kLandmarkCount>& positions_mm);
  /// Number of landmarks with a positive weight.
  int presentCount() const;
};

/// What the fit compares (docs/fitting.md, "Landmark conventions").
enum class FitResidual {
  /// Every landmark's position. Right when the landmarks are joint centres
  /// (the model's own landmarks, OpenPose-style anatomical keypoints).
  Positions,
  /// The palm landmarks (wrist, thumb CMC, finger MCPs) by position, every
  /// other landmark by the direction of the bone that ends at it, taken at
  /// the model's bone length. Right for MediaPipe, whose landmarks are not
  /// joint centres: its knuckles sit wider apart than the model's MCP centres
  /// and its phalanges have other proportions, which would otherwise show up
  /// as false spread and bend.
  BoneDirections,
};

/// Settings of a fit. Plain data with documented defaults; check with isValid.
struct FitOptions {
  /// Which hand the landmarks show. A left hand is fitted as the mirror image
  /// of the right (docs/conventions.md, "Left hand").
  Side side = Side::Right;
  FitResidual residual = FitResidual::Positions;

  /// Huber loss scale, mm: a landmark whose residual is below this counts
  /// quadratically, beyond it linearly, so a few wild landmarks cannot drag
  /// the hand. 15 mm keeps Gaussian noise of σ = 5 mm per axis (residual
  /// norms mostly below 3σ) in the quadratic zone. 0 disables the robust loss.
  double huber_scale_mm = 15.0;

  /// Bounds on the fitted hand length, mm (wrist crease to middle fingertip,
  /// the model's HL scaled). Default: ANSUR II 2012 (handshape-reference §3.1),
  /// about the female P1 (181.1 - 2.33 × 10.1 = 157.6) and the male P99
  /// (193.3 + 2.33 × 9.9 = 216.4), widened to [150, 225] for the children and
  /// large hands outside a military survey.
  double min_hand_length_mm = 150.0;
  double max_hand_length_mm = 225.0;

  /// Solver limits. A frame of 21 landmarks converges in 3-30 iterations
  /// (docs/fitting.md).
  int max_iterations = 100;
  /// Relative decrease of the cost below which the solver stops (Ceres
  /// function_tolerance). The last iterations before 1e-7 zigzag along the
  /// correlations' kinks (PIP = max(bend - 90, hook)) and change the fitted
  /// landmarks by less than 0.01 mm in the median (docs/fitting.md); 1e-4
  /// stops before them. 1e-3 saves another quarter of the iterations but
  /// stops some fits early in a slow valley (docs/fitting.md, "Solver").
  /// Noise-free data still converge fully: their cost falls by large factors
  /// until the parameters settle.
  double function_tolerance = 1e-4;
  /// Relative step size below which the solver stops (Ceres parameter_tolerance).
  double parameter_tolerance = 1e-8;

  /// A frame needs at least this many present landmarks, of which at least 3
  /// palm landmarks (wrist, thumb CMC, MCPs) to fix the hand's pose and size
  /// from a cold start. Below that the fit is not attempted.
  int min_landmarks = 6;

  /// Sequences: when a warm-started frame ends with an RMS residual above
  /// this (mm; of what the fit compares, sqrt(2 × final cost / landmarks
  /// present), so bone directions in bone mode), it is refitted from the
  /// closed-form guess and the better fit kept (a fast movement can leave
  /// the previous frame's pose in another basin). 0 disables the check.
  double cold_restart_rms_mm = 12.0;

  /// BoneDirections only: the weight of each chain's first bone (finger
  /// MCP→PIP, thumb CMC→MCP) relative to the others. MediaPipe places its
  /// finger MCP landmark so that the proximal bone looks less flexed than it
  /// is and puts the difference at the PIP (tfjs-asl-hand README); with the
  /// correlations (PIP = hook, DIP = 2/3 hook), the middle and distal bones'
  /// directions determine the MCP bend on their own, so the proximal bone
  /// can be trusted less. 1 = like every other bone. docs/fitting.md.
  double proximal_bone_weight = 1.0;

  /// Where the tracker puts the six palm landmarks (wrist, thumb CMC, index,
  /// middle, ring and pinky MCP, in that order) relative to the model's joint
  /// centres: an offset in the palm frame (docs/conventions.md), as a
  /// fraction of the hand length, so that it scales with the fitted hand.
  /// Zero for joint-centre landmarks (the model's own). The fit compares
  /// each observed palm landmark with joint centre + offset, and reports its
  /// residual against that point. docs/fitting.md, "Where MediaPipe puts the
  /// palm".
  std::array<Vec3, 6> palm_landmark_offset_per_hl = detail::zeroPalmOffsets();

  /// Reading the wrist's angles off the arm points (fitting/arm.h).
  ArmFitOptions arm{};

  /// The options for MediaPipe landmarks (docs/fitting.md, "Landmark
  /// conventions"): BoneDirections, proximal_bone_weight 0.1, and the palm
  /// offsets measured on MediaPipe's world landmarks (mediaPipePalmOffsets).
  static FitOptions mediaPipe();

  /// True if every setting is usable; otherwise false with the reason in *why
  /// (if not null).
  [[nodiscard]] bool isValid(std::string* why) const;
};

/// Why a fit stopped. Whether the HandFit's pose was updated is part of each
/// value's contract.
enum class FitTermination {
  /// A convergence tolerance was met. The pose is the fitted one.
  Converged,
  /// The iteration limit was reached first. The pose is the best found; it is
  /// usually close, check the residuals.
  NoConvergence,
  /// Too few present landmarks (FitOptions::min_landmarks). The pose was not
  /// fitted: it is the warm start if one was given, else the neutral hand.
  InsufficientLandmarks,
  /// The solver failed (non-finite cost, numerical trouble). The pose was
  /// not updated, as for InsufficientLandmarks.
  Failure,
};
std::string_view name(FitTermination t);

/// Where the solver started.
enum class FitStart {
  /// No usable previous fit: the closed-form guess (Fitter::fit).
  Cold,
  /// The previous frame's fit.
  Warm,
  /// A previous fit was given, but the closed-form guess explained the frame
  /// better (a lower starting cost, or a warm fit whose RMS residual exceeded
  /// FitOptions::cold_restart_rms_mm refitted from the guess at a lower cost).
  ClosedFormInstead,
};
std::string_view name(FitStart s);

/// What happened during one fit.
struct FitReport {
  FitTermination termination = FitTermination::Failure;
  /// The solver's own words (or that four rejected steps in a row ended it),
  /// or why no fit was tried.
  std::string message;
  int iterations = 0;               ///< solver iterations (successful and not)
  FitStart start = FitStart::Cold;  ///< where the solver started
  /// Cost = ½ Σ weight × huber(residual²), mm², before and after. With the
  /// Huber loss this is not a sum of squares: compare it between fits of the
  /// same options only.
  double initial_cost = 0;
  double final_cost = 0;
  /// Per landmark: distance between the fitted and the observed position, mm,
  /// or nullopt for a missing landmark (weight 0). Always positions, whatever
  /// FitOptions::residual compared.
  std::array<std::optional<double>, kLandmarkCount> residual_mm{};

  /// True if the pose is a fitted one (Converged or NoConvergence).
  bool usable() const;
  /// Median, 95th percentile and root mean square of the present landmarks'
  /// residuals, mm (0 if none).
  double medianResidualMm() const;
  double percentileResidualMm(double p) const;
  double rmsResidualMm() const;
  /// One line: "converged in 7 iterations (warm), cost 812 -> 41.2, residual
  /// median 3.1 mm, max 8.0 mm".
  std::string briefReport() const;
};

/// The result of a fit: controls, where the hand is and how big it is.
struct HandFit {
  HandshapeControls controls;
  /// World from palm: world landmarks = root.apply(scale × model landmarks),
  /// for the model's landmarks of FitOptions::side (PoseOptions{side, root}
  /// with the model scaled by `scale` reproduces them).
  Transform root;
  /// Fitted hand length / the model's hand length.
  double scale = 1.0;
  FitReport report;
  /// The wrist's angles and the hand's orientation in the signer's space,
  /// when the frame's arm points include an elbow and the pose is a fit
  /// (fitArm against `root`); nullopt otherwise.
  std::optional<ArmFit> arm;

  /// The fitted hand length, mm.
  double handLengthMm(const HandModel& model) const { return scale * model.handLength(); }
  /// The fitted landmarks in the world frame, mm.
  std::array<Vec3, kLandmarkCount> landmarks(const HandModel& model, Side side) const;
};

/// Per finger, its bend-plane normal at each whole degree of spread (an
/// implementation detail of the closed-form guess).
using SpreadAxes = std::array<std::vector<Vec3>, kFingerCount>;

/// Fits landmarks with one model and one set of options. The model is
/// copied; the Fitter is immutable and fit() may run on several threads.
class Fitter {
 public:
  /// Asserts options.isValid() (check user-given options first).
  explicit Fitter(const HandModel& model, const FitOptions& options = {});

  /// Fits one frame. Without a usable `warm_start` the solver starts from a
  /// closed-form guess: a similarity alignment of the palm landmarks, then
  /// each chain's angles read off its landmarks. With one (a previous
  /// frame's fit) it starts from whichever of the two has the lower cost, and
  /// refits from the guess when a warm fit explains the landmarks badly
  /// (FitOptions::cold_restart_rms_mm). FitReport::start says which.
  HandFit fit(const ObservedLandmarks& observed, const HandFit* warm_start = nullptr) const;

  const HandModel& model() const { return model_; }
  const FitOptions& options() const { return options_; }

 private:
  HandFit fitHand(const ObservedLandmarks& observed, const HandFit* warm_start) const;
  HandFit solve(const ObservedLandmarks& observed, const HandFit& start, FitStart how,
                const HandFit* alternative = nullptr) const;
  HandFit coldStart(const ObservedLandmarks& observed) const;

  HandModel model_;
  FitOptions options_;
  SpreadAxes spread_axes_;  ///< for the closed-form guess (fitter.cpp)
};

/// Which hand a sequence shows, when the file does not say: fits up to
/// `sample_frames` frames spread over the sequence (those with enough
/// landmarks) as a right and as a left hand, with `options` otherwise, and
/// returns the side with the lower total cost. A mirror image cannot be
/// posed by a rotation, so the wrong side costs far more (docs/fitting.md).
/// Right if no frame can be fitted.
Side inferSide(const HandModel& model, FitOptions options,
               std::span<const ObservedLandmarks> frames, int sample_frames = 15);

/// Called after each frame of a sequence with (frames done, frame count).
using FitProgress = std::function<void(std::size_t, std::size_t)>;

/// Fits a sequence frame by frame, each warm-started from the last usable fit
/// (cold for the first frame and after a frame that could not be fitted).
std::vector<HandFit> fitSequence(const Fitter& fitter, std::span<const ObservedLandmarks> frames,
                                 const FitProgress& progress = {});

/// Where the observed palm landmarks sit relative to the fitted joint
/// centres: per palm landmark (FitOptions::palm_landmark_offset_per_hl's
/// order and units), the per-axis median over the usable fits of the observed
/// point in the fitted palm frame less the joint centre. `fits` are the
/// fitter's results for `frames` (same length), their residuals whatever
/// offsets they were fitted with. Zero for a landmark no fit saw.
std::array<Vec3, 6> measurePalmOffsets(const Fitter& fitter,
                                       std::span<const ObservedLandmarks> frames,
                                       std::span<const HandFit> fits);

/// A tracker's palm offsets calibrated on a recording: starting from
/// `options`' offsets, `rounds` times fit the sequence and re-measure
/// (measurePalmOffsets). docs/fitting.md, "Where MediaPipe puts the palm".
std::array<Vec3, 6> calibratePalmOffsets(const HandModel& model, const FitOptions& options,
                                         std::span<const ObservedLandmarks> frames, int rounds = 3);

}  // namespace handshape
