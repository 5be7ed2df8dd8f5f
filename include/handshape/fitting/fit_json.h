#pragma once
// The handshape-fit/1 document: what `handshape fit` writes for a fitted
// landmark sequence (docs/file_formats.md, "handshape-fit/1"; its fields in
// docs/cli.md, "handshape fit"). It records the fitter's own types (FitReport,
// HandFit, ArmFit, HandshapeMatch), so it lives beside them in the fitting
// target rather than in formats/, which the fitting target depends on
// (docs/architecture.md). Numbers are rounded for reading: millimetres and
// degrees to 0.001, directions to 1e-4, quaternions and the image scale to
// 1e-6, palm offsets to 1e-5. There is no reader in C++: the document's
// readers are the scripts (scripts/, tests/mediapipe/).
//
//   FitRecord record;  // what was fitted, how, and the fits
//   std::cout << fitJson(record, model).dump(2);

#include "handshape/fitting/fitter.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/formats/landmarks.h"
#include "handshape/formats/pose_format.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// Where a fit's side came from ("hand_from").
enum class FitSideSource { Flag, File, Inferred };
std::string_view name(FitSideSource s);  ///< "flag", "file", "inferred"

/// Where the palm landmark offsets came from ("palm_offsets"."from";
/// FitOptions::palm_landmark_offset_per_hl).
enum class PalmOffsetSource { Tracker, None, Calibrated };
std::string_view name(PalmOffsetSource s);  ///< "tracker", "none", "calibrated"

/// The figures of a sequence's "summary", unrounded (the CLI's line on
/// standard error prints them as they are).
struct FitSummary {
  std::size_t frames = 0;
  std::size_t fitted = 0;  ///< frames whose FitReport::usable()
  /// Over the fitted frames: the median of their median residuals, the
  /// median and the 95th percentile of their 95th-percentile residuals, mm
  /// (0 without a fitted frame).
  double median_of_frame_median_residual_mm = 0;
  double median_of_frame_p95_residual_mm = 0;
  double p95_of_frame_p95_residual_mm = 0;
  std::size_t arm_frames = 0;   ///< fitted frames with an ArmFit
  std::size_t arm_clamped = 0;  ///< of those, the ones whose wrist angles were clamped
  std::size_t arm_forearm_rotation_known = 0;
  /// Medians of the unclamped wrist angles over arm_frames (the forearm
  /// rotation over the frames that know it), degrees; nullopt when none.
  std::optional<double> median_flexion, median_deviation, median_forearm_rotation;
};
FitSummary summarizeFits(std::span<const HandFit> fits);

/// The pixel-to-millimetre scale a `.pose` file's hand was fitted at
/// (imageHandScale, docs/fitting.md "Image coordinates").
struct FitImageScale {
  std::string component;  ///< the .pose component, e.g. "RIGHT_HAND_LANDMARKS"
  ImageHandScale scale;
  double palm_mm = 0;  ///< the model's palm length the image palm was scaled to
};

/// One hand's fitted sequence and how it was fitted: what one handshape-fit/1
/// document (or one of a .pose file's "hands") records.
struct FitRecord {
  std::string input;  ///< the input as named on the command line ("-": standard input)
  LandmarkUnits units = LandmarkUnits::WorldMetres;  ///< the input's units
  Side side = Side::Right;                           ///< the side fitted
  FitSideSource side_from = FitSideSource::Inferred;
  std::optional<Side> file_handedness;  ///< the file's own "handedness", when it has one
  FitResidual residual = FitResidual::BoneDirections;
  std::array<Vec3, 6> palm_offsets_per_hl = detail::zeroPalmOffsets();
  PalmOffsetSource palm_offsets_from = PalmOffsetSource::Tracker;
  std::vector<HandFit> fits;  ///< one per input frame, in order
  /// Per frame (as many as `fits`), the ranked candidates written as the
  /// frame's "nearest" when its fit is usable.
  std::vector<std::vector<HandshapeMatch>> nearest;
  /// A .pose file's hand: "units" is image_px and "component" and
  /// "image_scale" are written.
  std::optional<FitImageScale> image;
};

/// The handshape-fit/1 document of one hand's sequence: the fitting's
/// settings, each frame's report, handshape, root, hand length, arm reading
/// and nearest candidates, the "summary" (summarizeFits) and the "segments"
/// (runs of frames with the same nearest candidate). `model` is the one the
/// fits were made with. Contract: record.nearest.size() == record.fits.size().
nlohmann::json fitJson(const FitRecord& record, const HandModel& model);

/// The handshape-fit/1 document of a .pose file: {"format", "input", "fps",
/// "hands": [fitJson per hand], "absent_hands": [sides not fitted]}.
nlohmann::json fitPoseJson(const std::string& input, double fps, std::span<const FitRecord> hands,
                           std::span<const Side> absent_hands, const HandModel& model);

}  // namespace handshape
