#pragma once
// `handshape fit LANDMARKS.json [-o OUT]`: fit the model's controls, pose and
// size to tracked hand landmarks, one frame or a sequence (docs/cli.md,
// docs/fitting.md). registerFitCommands parses the flags into
// FitSettings.

#include "handshape/fitting/fitter.h"

#include <CLI/CLI.hpp>

#include "commands.h"
#include <optional>
#include <string>

namespace handshape::cli {

struct CliContext;

struct FitSettings {
  std::string input = "-";   ///< landmark JSON (formats/landmarks.h), or "-"
  std::string output;        ///< empty: standard output; else written atomically
  std::optional<Side> side;  ///< unset: the file's handedness, else inferred (inferSide)
  /// Unset: FitOptions::mediaPipe() (bone directions) for MediaPipe-style
  /// input, FitOptions{} (positions) when the file is in the model's own
  /// millimetres.
  std::optional<FitResidual> residual;
  /// Where the palm landmarks sit against the joint centres
  /// (FitOptions::palm_landmark_offset_per_hl): Tracker = the input's
  /// convention (MediaPipe's measured offsets for MediaPipe-style input, none
  /// for model millimetres), None = joint centres, Calibrate = measured on
  /// the input itself (calibratePalmOffsets) before the fit.
  enum class PalmOffsets { Tracker, None, Calibrate } palm_offsets = PalmOffsets::Tracker;
  /// Named handshapes (a JSON array of handshape/1, or {"handshapes": [...]})
  /// to rank each frame against. Empty: the built-in handshape library's
  /// distinct handshapes (entries sharing another's handshape left out).
  std::string shapes;
  int nearest_count = 3;  ///< candidates listed per frame
  /// Read the arm points the input gives (elbow, shoulders: .pose body
  /// components, the envelope's "arm") into wrist angles and an orientation
  /// per frame (docs/fitting.md, "Orientation from the arm"). false: the hand
  /// alone, as without arm points.
  bool use_arm = true;
  /// Progress bar on standard error: only when it is a terminal and the input
  /// has at least this many frames.
  std::size_t progress_min_frames = 50;
  OutputSettings output_format;
};

/// Exit codes: kExitOk, kExitBadInput (unreadable or non-metric landmarks, a
/// bad shapes file, an unwritable output).
int runFit(const FitSettings& settings);

/// Registers fit on the app (cli_context.h).
void registerFitCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
