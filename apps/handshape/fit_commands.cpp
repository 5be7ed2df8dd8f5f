#include "fit_commands.h"

#include "handshape/core/file_io.h"
#include "handshape/fitting/fit_json.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/fitting/observations.h"
#include "handshape/formats/holistic_json.h"
#include "handshape/formats/landmarks.h"
#include "handshape/formats/pose_format.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_context.h"
#include "cli_util.h"
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace handshape::cli {
namespace {

constexpr std::size_t kMaxShapesFileBytes = 16 * kMiB;

void drawProgress(std::size_t done, std::size_t total) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\rfitting [%s] %zu/%zu", bar.c_str(), done, total);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// Candidates: the built-in library's entries unless --shapes names a file.
// Entries that share another's handshape by a movement (J = I + movement)
// are left out: a static frame cannot tell them apart. Those that share it by
// an orientation (P = K turned) compete only in frames whose orientation the
// arm gives (docs/fitting.md, "Nearest handshape").
Result<std::vector<NamedHandshape>> candidateShapes(const FitSettings& settings) {
  std::vector<NamedHandshape> shapes;
  if (settings.shapes.empty()) {
    for (const LibraryEntry& e : HandshapeLibrary::builtin().entries()) {
      NamedHandshape shape(e.displayName(), e.handshape.controls);
      if (!e.same_handshape_as.empty()) {
        if (!e.handshape.orientation) continue;
        shape.orientation = e.handshape.orientation;
        shape.needs_orientation = true;
      }
      shapes.push_back(std::move(shape));
    }
    return shapes;
  }
  Result<std::string> text =
      readTextFile(settings.shapes, kMaxShapesFileBytes, "a handshapes file");
  if (!text) return Error{text.error()};  // the message starts with the file's name
  Result<std::vector<NamedHandshape>> parsed = parseNamedHandshapes(text.value());
  if (!parsed) return Error{settings.shapes + ": " + parsed.error()};
  return parsed;
}

// Fits one hand's sequence (metric units) into the record a handshape-fit/1
// document is written from (fitting/fit_json.h). `side` overrides the flag
// and the inference; `summary_line` gets the line for standard error.
FitRecord fitHand(const LandmarkSequence& sequence, const FitSettings& settings,
                  const std::vector<NamedHandshape>& shapes, std::optional<Side> side,
                  std::string& summary_line) {
  const HandModel& model = HandModel::standard();
  const std::vector<ObservedLandmarks> frames = observedLandmarks(sequence, settings.use_arm);
  // The model's own millimetres are joint centres; everything else a reader
  // gives is MediaPipe's skeleton (docs/fitting.md, "Landmark conventions").
  FitOptions options =
      sequence.units == LandmarkUnits::ModelMillimetres ? FitOptions{} : FitOptions::mediaPipe();
  if (settings.residual) options.residual = *settings.residual;
  using PalmOffsets = FitSettings::PalmOffsets;
  if (settings.palm_offsets == PalmOffsets::None)
    options.palm_landmark_offset_per_hl = FitOptions{}.palm_landmark_offset_per_hl;
  const bool inferred = !side.has_value();
  options.side = side ? *side : inferSide(model, options, frames);
  if (settings.palm_offsets == PalmOffsets::Calibrate)
    options.palm_landmark_offset_per_hl = calibratePalmOffsets(model, options, frames);
  const Fitter fitter(model, options);

  const bool show_progress =
      isatty(fileno(stderr)) != 0 && frames.size() >= settings.progress_min_frames;
  FitRecord record;
  record.fits =
      fitSequence(fitter, frames, show_progress ? FitProgress(drawProgress) : FitProgress{});
  record.input = settings.input;
  record.units = sequence.units;
  record.side = options.side;
  record.side_from = inferred        ? FitSideSource::Inferred
                     : settings.side ? FitSideSource::Flag
                                     : FitSideSource::File;
  record.file_handedness = sequence.handedness;
  record.residual = options.residual;
  record.palm_offsets_per_hl = options.palm_landmark_offset_per_hl;
  record.palm_offsets_from =
      settings.palm_offsets == PalmOffsets::Calibrate ? PalmOffsetSource::Calibrated
      : settings.palm_offsets == PalmOffsets::None    ? PalmOffsetSource::None
                                                      : PalmOffsetSource::Tracker;

  // With the arm's orientation, H and U (P and K, Q and G) are told apart by
  // it; without, they are one candidate (docs/fitting.md, "Nearest
  // handshape").
  const HandshapeMatcher matcher(model, shapes);
  const auto count = static_cast<std::size_t>(settings.nearest_count);
  for (const HandFit& fit : record.fits) {
    if (!fit.report.usable()) {
      record.nearest.emplace_back();  // a frame without a fit has no candidates
      continue;
    }
    record.nearest.push_back(
        fit.arm ? matcher.nearest(fit.controls, count, fit.arm->orientation, record.side)
                : matcher.nearest(fit.controls, count));
  }

  const FitSummary summary = summarizeFits(record.fits);
  std::ostringstream line;
  line << "fitted " << summary.fitted << " of " << summary.frames << " frames as a "
       << name(options.side) << " hand" << (inferred ? " (inferred)" : "")
       << "; per-frame residual: median " << summary.median_of_frame_median_residual_mm
       << " mm, p95 " << summary.median_of_frame_p95_residual_mm << " mm (medians over frames)";
  summary_line = line.str();
  return record;
}

int writeDocument(const FitSettings& settings, const nlohmann::json& out) {
  const std::string text = settings.output_format.compact ? out.dump() : out.dump(2);
  if (settings.output.empty()) {
    std::cout << text << '\n';
  } else if (Status s = writeFileAtomic(settings.output, text + "\n"); !s) {
    std::cerr << "Error writing " << s.error() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

bool isPoseFile(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".pose") == 0;
}

// The model's wrist to middle-finger MCP distance in MediaPipe's skeleton at
// rest: the length an image hand's palm is scaled to (docs/fitting.md,
// "Image coordinates").
double modelPalmLengthMm(const HandModel& model) {
  HandPose pose;
  poseFromControls(model, HandshapeControls{}, pose);
  const LandmarkFrame f = landmarkFrameFromPose(pose, Side::Right, LandmarkUnits::ModelMillimetres);
  return (f.points[9] - f.points[0]).norm();
}

// How a hand component of the input is named in the document's "component".
using ComponentName = std::string (*)(const PoseComponent& component, Side side);

// `handshape fit FILE.pose` (and MediaPipe Holistic JSON, read into the same
// form: formats/holistic_json.h): each hand component with a detected frame
// (or the one --hand names) fitted on its own, its side from the component,
// after an isotropic pixel-to-millimetre scale (the files are image
// coordinates). One document, "hands": [handshape-fit/1 per hand].
int fitPoseHands(const FitSettings& settings, const std::vector<NamedHandshape>& shapes,
                 const PoseFile& file, ComponentName component_name) {
  const double palm_mm = modelPalmLengthMm(HandModel::standard());
  std::vector<FitRecord> hands;
  std::vector<Side> absent;
  std::vector<std::string> lines;
  for (Side side : {Side::Left, Side::Right}) {
    if (settings.side && *settings.side != side) continue;
    Result<LandmarkSequence> hand = poseHandLandmarks(file, side);
    if (!hand) {
      if (!settings.side) {  // both asked: a file may hold one hand only
        absent.push_back(side);
        continue;
      }
      std::cerr << "Error loading " << displayName(settings.input) << ": " << hand.error() << '\n';
      return kExitBadInput;
    }
    const PoseComponent& component = *file.header.component(*poseHandComponent(file.header, side));
    if (component.format.size() < 4) {  // "XYC": no depth, no 3D fit
      std::cerr << "Error loading " << displayName(settings.input) << ": " << component.name
                << " has no z (point format " << component.format
                << "); fitting needs 3D landmarks\n";
      return kExitBadInput;
    }
    Result<ImageHandScale> scale = imageHandScale(hand.value(), palm_mm);
    if (!scale) {
      absent.push_back(side);
      continue;
    }
    std::string line;
    FitRecord record = fitHand(scaledToWorldMetres(hand.value(), scale.value().mm_per_unit),
                               settings, shapes, side, line);
    FitImageScale image;
    image.component = component_name(component, side);
    image.scale = scale.value();
    image.palm_mm = palm_mm;
    record.image = std::move(image);
    hands.push_back(std::move(record));
    lines.push_back(std::string(name(side)) + ": " + line);
  }
  if (hands.empty()) {
    std::cerr << "Error loading " << displayName(settings.input)
              << ": no hand with a detected frame\n";
    return kExitBadInput;
  }
  const nlohmann::json out =
      fitPoseJson(settings.input, file.fps, hands, absent, HandModel::standard());
  if (const int code = writeDocument(settings, out); code != kExitOk) return code;
  for (const std::string& l : lines) std::cerr << l << '\n';
  return kExitOk;
}

int runFitPose(const FitSettings& settings, const std::vector<NamedHandshape>& shapes) {
  Result<PoseFile> file = readPoseFile(settings.input);
  if (!file) {
    std::cerr << "Error loading " << file.error() << '\n';
    return kExitBadInput;
  }
  return fitPoseHands(settings, shapes, file.value(),
                      [](const PoseComponent& c, Side) { return c.name; });
}

// MediaPipe Holistic JSON: its hands are named by the member they came from
// (docs/file_formats.md, "MediaPipe Holistic JSON").
int runFitHolistic(const FitSettings& settings, const std::vector<NamedHandshape>& shapes,
                   const HolisticFile& file) {
  if (!file.image_size)
    std::cerr << "Warning: " << displayName(settings.input)
              << " gives no image width and height; its normalised x and y are one unit only "
                 "for a square image (docs/fitting.md, \"Image coordinates\")\n";
  return fitPoseHands(settings, shapes, file.pose, [](const PoseComponent&, Side side) {
    return std::string(side == Side::Left ? "leftHandLandmarks" : "rightHandLandmarks");
  });
}

}  // namespace

int runFit(const FitSettings& settings) {
  Result<std::vector<NamedHandshape>> shapes = candidateShapes(settings);
  if (!shapes) {
    std::cerr << "Error loading " << shapes.error() << '\n';
    return kExitBadInput;
  }
  if (isPoseFile(settings.input)) return runFitPose(settings, shapes.value());
  // JSON: MediaPipe Holistic results when they have that shape, else hand
  // landmarks (docs/cli.md, "handshape fit"). The text is read once (standard
  // input cannot be read twice), up to the larger Holistic limit.
  Result<std::string> text =
      readTextFile(settings.input, kMaxHolisticFileBytes, "a landmark or Holistic JSON file");
  if (!text) {  // the message starts with the file's name
    std::cerr << "Error loading " << text.error() << '\n';
    return kExitBadInput;
  }
  if (std::optional<Result<HolisticFile>> holistic = parseIfHolisticJson(text.value())) {
    if (!*holistic) {
      std::cerr << "Error loading " << displayName(settings.input) << ": " << holistic->error()
                << '\n';
      return kExitBadInput;
    }
    return runFitHolistic(settings, shapes.value(), holistic->value());
  }
  if (text.value().size() > kMaxLandmarkFileBytes) {
    std::cerr << "Error loading " << displayName(settings.input) << ": over "
              << byteSize(kMaxLandmarkFileBytes) << ", the limit for a landmark file\n";
    return kExitBadInput;
  }
  Result<LandmarkSequence> read = parseLandmarks(text.value());
  if (!read) {
    std::cerr << "Error loading " << displayName(settings.input) << ": " << read.error() << '\n';
    return kExitBadInput;
  }
  const LandmarkSequence& sequence = read.value();
  if (!isMetric(sequence.units)) {
    std::cerr << "Error loading " << displayName(settings.input) << ": landmarks are in "
              << name(sequence.units)
              << "; fitting needs metric landmarks (MediaPipe world landmarks in metres, or "
                 "model millimetres)\n";
    return kExitBadInput;
  }
  std::string line;
  const FitRecord record = fitHand(sequence, settings, shapes.value(), settings.side, line);
  const nlohmann::json out = fitJson(record, HandModel::standard());
  if (const int code = writeDocument(settings, out); code != kExitOk) return code;
  std::cerr << line << '\n';
  return kExitOk;
}

void registerFitCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    FitSettings fit;
    std::string hand, residual, palm_offsets = "tracker";
  };
  const auto st = std::make_shared<State>();
  FitSettings& fit = st->fit;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "Fit the controls, pose and size to hand landmarks (one frame or a sequence)");
  fit_cmd
      ->add_option(
          "landmarks", fit.input,
          "landmark JSON (MediaPipe, tfjs arrays, handshape-landmarks/1), a pose-format .pose "
          "file (each hand fitted), or -")
      ->required();
  fit_cmd->add_option("-o,--output", fit.output, "write the fit here (default: standard output)");
  fit_cmd
      ->add_option("--hand", st->hand,
                   "the hand the landmarks show (default: inferred; .pose: both)")
      ->check(CLI::IsMember({"left", "right"}));
  fit_cmd
      ->add_option("--residual", st->residual,
                   "compare positions, or bones by direction (default: bones for MediaPipe)")
      ->check(CLI::IsMember({"positions", "bones"}));
  fit_cmd
      ->add_option("--palm-offsets", st->palm_offsets,
                   "palm landmarks vs joint centres: tracker (default), none, or calibrate on "
                   "this input")
      ->check(CLI::IsMember({"tracker", "none", "calibrate"}));
  fit_cmd->add_option("--shapes", fit.shapes,
                      "named handshapes to rank each frame against (default: the library)");
  fit_cmd->add_option("--nearest", fit.nearest_count, "candidates listed per frame")
      ->default_val(3)
      ->check(CLI::Range(1, 100));
  fit_cmd->add_flag("!--no-arm", fit.use_arm,
                    "ignore the arm points (elbow, shoulders): no wrist angles, H read as U");
  fit_cmd->add_flag("--compact", fit.output_format.compact, "write one-line JSON");
  fit_cmd->callback([&context, st] {
    context.command = [st] {
      FitSettings& s = st->fit;
      if (!st->hand.empty()) s.side = st->hand == "left" ? Side::Left : Side::Right;
      if (!st->residual.empty())
        s.residual =
            st->residual == "positions" ? FitResidual::Positions : FitResidual::BoneDirections;
      using PalmOffsets = FitSettings::PalmOffsets;
      s.palm_offsets = st->palm_offsets == "none"        ? PalmOffsets::None
                       : st->palm_offsets == "calibrate" ? PalmOffsets::Calibrate
                                                         : PalmOffsets::Tracker;
      return runFit(s);
    };
  });
}

}  // namespace handshape::cli
