#include "fit_commands.h"

#include "handshape/core/file_io.h"
#include "handshape/core/statistics.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/landmarks.h"
#include "handshape/formats/pose_format.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace handshape::cli {
namespace {

std::string displayName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

constexpr std::size_t kMaxShapesFileBytes = 16 * kMiB;

// Landmark frames in mm with weights: a present point weighs its confidence.
std::vector<ObservedLandmarks> observations(const LandmarkSequence& sequence, bool use_arm) {
  const double to_mm = sequence.units == LandmarkUnits::WorldMetres ? 1000.0 : 1.0;
  std::vector<ObservedLandmarks> out;
  out.reserve(sequence.frames.size());
  for (const LandmarkFrame& f : sequence.frames) {
    ObservedLandmarks o;
    for (std::size_t i = 0; i < kLandmarkCount; ++i) {
      o.weights[i] = f.present[i] ? std::clamp(f.confidence[i], 0.0, 1.0) : 0.0;
      o.positions_mm[i] = f.present[i] ? Vec3(to_mm * f.points[i]) : Vec3::Zero();
    }
    if (use_arm && f.arm && f.arm->any()) {
      ObservedArm arm;
      for (const auto& [from, to] :
           {std::pair<const ArmPoint*, ObservedArmPoint*>{&f.arm->elbow, &arm.elbow},
            {&f.arm->shoulder, &arm.shoulder},
            {&f.arm->other_shoulder, &arm.other_shoulder}}) {
        if (!from->present()) continue;
        to->position_mm = to_mm * from->position;
        to->weight = std::clamp(from->confidence, 0.0, 1.0);
      }
      o.arm = arm;
    }
    out.push_back(o);
  }
  return out;
}

std::string_view residualName(FitResidual r) {
  return r == FitResidual::Positions ? "positions" : "bone_directions";
}

nlohmann::json number(double v, double scale = 1000.0) {
  return std::round(v * scale) / scale;  // keep the JSON readable: 0.001 units
}

nlohmann::json wristJson(const WristAngles& w, bool rotation_known) {
  return {{"flexion", number(w.flexion)},
          {"deviation", number(w.deviation)},
          {"forearm_rotation",
           rotation_known ? nlohmann::json(number(w.forearm_rotation)) : nlohmann::json(nullptr)}};
}

// The arm's reading of a frame (docs/fitting.md, "Orientation from the arm";
// docs/file_formats.md, "handshape-fit/1").
nlohmann::json armJson(const ArmFit& arm) {
  nlohmann::json j;
  j["wrist"] = wristJson(arm.wrist, arm.forearm_rotation_known);
  j["wrist_unclamped"] = wristJson(arm.unclamped, arm.forearm_rotation_known);
  j["clamped"] = arm.clamped;
  j["forearm_rotation_known"] = arm.forearm_rotation_known;
  j["elbow_bend_deg"] =
      arm.elbow_bend_deg ? nlohmann::json(number(*arm.elbow_bend_deg)) : nlohmann::json(nullptr);
  j["signer_frame"] = std::string(name(arm.signer_frame));
  const Vec3& f = arm.orientation.fingers;
  const Vec3& p = arm.orientation.palm;
  j["orientation"] = {{"fingers", {number(f.x(), 1e4), number(f.y(), 1e4), number(f.z(), 1e4)}},
                      {"fingers_name", directionName(f)},
                      {"palm", {number(p.x(), 1e4), number(p.y(), 1e4), number(p.z(), 1e4)}},
                      {"palm_name", directionName(p)}};
  return j;
}

nlohmann::json frameJson(std::size_t index, const HandFit& fit, const HandModel& model, Side side,
                         const HandshapeMatcher* matcher, int nearest_count) {
  nlohmann::json j;
  j["frame"] = index;
  const FitReport& r = fit.report;
  nlohmann::json report;
  report["termination"] = std::string(name(r.termination));
  report["message"] = r.message;
  report["iterations"] = r.iterations;
  report["start"] = std::string(name(r.start));
  report["initial_cost"] = number(r.initial_cost);
  report["final_cost"] = number(r.final_cost);
  nlohmann::json residuals = nlohmann::json::array();
  for (const std::optional<double>& d : r.residual_mm)
    residuals.push_back(d ? nlohmann::json(number(*d)) : nlohmann::json(nullptr));
  report["residual_mm"] = residuals;
  report["residual_median_mm"] = number(r.medianResidualMm());
  report["residual_p95_mm"] = number(r.percentileResidualMm(0.95));
  j["report"] = report;
  if (!r.usable()) return j;  // no pose to give
  j["handshape"] = toJson(Handshape{"", side, fit.controls});
  const QuaternionWxyz q = quaternionWxyz(fit.root.rotation);
  j["root"] = {
      {"rotation_wxyz", {number(q.w, 1e6), number(q.x, 1e6), number(q.y, 1e6), number(q.z, 1e6)}},
      {"translation_mm",
       {number(fit.root.translation.x()), number(fit.root.translation.y()),
        number(fit.root.translation.z())}}};
  j["hand_length_mm"] = number(fit.handLengthMm(model));
  if (fit.arm) j["arm"] = armJson(*fit.arm);
  if (matcher != nullptr) {
    // With the arm's orientation, H and U (P and K, Q and G) are told apart
    // by it; without, they are one candidate (docs/fitting.md, "Nearest
    // handshape").
    const auto count = static_cast<std::size_t>(nearest_count);
    const std::vector<HandshapeMatch> matches =
        fit.arm ? matcher->nearest(fit.controls, count, fit.arm->orientation, side)
                : matcher->nearest(fit.controls, count);
    nlohmann::json nearest = nlohmann::json::array();
    for (const HandshapeMatch& m : matches) {
      nlohmann::json n = {{"name", m.name}, {"distance_mm", number(m.distance_mm)}};
      if (m.orientation_deg) n["orientation_deg"] = number(*m.orientation_deg);
      nearest.push_back(std::move(n));
    }
    j["nearest"] = nearest;
  }
  return j;
}

// Runs of consecutive frames with the same nearest handshape: the sequence of
// shapes a transcriber reads off a video (fingerspelling: one run per held
// letter, short runs between them for the transitions). A frame without a
// fit ends a run. Every run is listed; "frames" lets a reader drop the short.
nlohmann::json segmentsJson(const nlohmann::json& frames) {
  nlohmann::json segments = nlohmann::json::array();
  std::string name;
  std::size_t first = 0;
  std::vector<double> distances;
  auto close = [&](std::size_t last) {
    if (name.empty()) return;
    segments.push_back({{"name", name},
                        {"first", first},
                        {"last", last},
                        {"frames", last - first + 1},
                        {"median_distance_mm", number(percentile(distances, 0.5))}});
    name.clear();
    distances.clear();
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const nlohmann::json& f = frames[i];
    const bool matched = f.contains("nearest") && !f["nearest"].empty();
    const std::string here = matched ? f["nearest"][0]["name"].get<std::string>() : "";
    if (here != name) {
      close(i - 1);
      name = here;
      first = i;
    }
    if (matched) distances.push_back(f["nearest"][0]["distance_mm"].get<double>());
  }
  close(frames.size() - 1);
  return segments;
}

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

// One handshape-fit/1 document for one hand's sequence (metric units).
// `side` overrides the flag and the inference; `quiet_summary` gets the line
// for standard error.
nlohmann::json fitDocument(const LandmarkSequence& sequence, const FitSettings& settings,
                           const std::vector<NamedHandshape>& shapes, std::optional<Side> side,
                           std::string& summary_line) {
  const HandModel& model = HandModel::standard();
  const std::vector<ObservedLandmarks> frames = observations(sequence, settings.use_arm);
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
  const std::vector<HandFit> fits =
      fitSequence(fitter, frames, show_progress ? FitProgress(drawProgress) : FitProgress{});

  const HandshapeMatcher matcher(model, shapes);
  nlohmann::json out;
  out["format"] = "handshape-fit/1";
  out["input"] = settings.input;
  out["units"] = std::string(name(sequence.units));
  out["hand"] = std::string(name(options.side));
  out["hand_from"] = !side ? "inferred" : settings.side ? "flag" : "file";
  if (sequence.handedness) out["file_handedness"] = std::string(name(*sequence.handedness));
  out["residual"] = std::string(residualName(options.residual));
  out["hand_model_length_mm"] = model.handLength();
  {
    nlohmann::json offsets = nlohmann::json::array();
    for (const Vec3& o : options.palm_landmark_offset_per_hl)
      offsets.push_back({number(o.x(), 1e5), number(o.y(), 1e5), number(o.z(), 1e5)});
    const char* from = settings.palm_offsets == PalmOffsets::Calibrate ? "calibrated"
                       : settings.palm_offsets == PalmOffsets::None    ? "none"
                                                                       : "tracker";
    out["palm_offsets"] = {{"from", from}, {"per_hand_length", offsets}};
  }
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> medians, p95s;
  std::vector<double> flexions, deviations, rotations;
  std::size_t fitted = 0, with_arm = 0, clamped = 0;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    list.push_back(frameJson(i, fits[i], model, options.side, &matcher, settings.nearest_count));
    if (!fits[i].report.usable()) continue;
    ++fitted;
    medians.push_back(fits[i].report.medianResidualMm());
    p95s.push_back(fits[i].report.percentileResidualMm(0.95));
    if (const std::optional<ArmFit>& arm = fits[i].arm) {
      ++with_arm;
      if (arm->clamped) ++clamped;
      flexions.push_back(arm->unclamped.flexion);
      deviations.push_back(arm->unclamped.deviation);
      if (arm->forearm_rotation_known) rotations.push_back(arm->unclamped.forearm_rotation);
    }
  }
  out["summary"] = {{"frames", fits.size()},
                    {"fitted", fitted},
                    {"median_of_frame_median_residual_mm", number(percentile(medians, 0.5))},
                    {"median_of_frame_p95_residual_mm", number(percentile(p95s, 0.5))},
                    {"p95_of_frame_p95_residual_mm", number(percentile(p95s, 0.95))}};
  if (with_arm > 0) {
    auto median = [](const std::vector<double>& v) {
      return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(number(percentile(v, 0.5)));
    };
    out["summary"]["arm"] = {{"frames", with_arm},
                             {"clamped", clamped},
                             {"forearm_rotation_known", rotations.size()},
                             {"median_flexion", median(flexions)},
                             {"median_deviation", median(deviations)},
                             {"median_forearm_rotation", median(rotations)}};
  }
  out["segments"] = segmentsJson(list);
  out["frames"] = list;

  std::ostringstream line;
  line << "fitted " << fitted << " of " << fits.size() << " frames as a " << name(options.side)
       << " hand" << (inferred ? " (inferred)" : "") << "; per-frame residual: median "
       << percentile(medians, 0.5) << " mm, p95 " << percentile(p95s, 0.5)
       << " mm (medians over frames)";
  summary_line = line.str();
  return out;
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

// `handshape fit FILE.pose`: each hand component with a detected frame
// (or the one --hand names) fitted on its own, its side from the component,
// after an isotropic pixel-to-millimetre scale (the files are image
// coordinates). One document, "hands": [handshape-fit/1 per hand].
int runFitPose(const FitSettings& settings, const std::vector<NamedHandshape>& shapes) {
  Result<PoseFile> file = readPoseFile(settings.input);
  if (!file) {
    std::cerr << "Error loading " << file.error() << '\n';
    return kExitBadInput;
  }
  const double palm_mm = modelPalmLengthMm(HandModel::standard());
  nlohmann::json hands = nlohmann::json::array();
  nlohmann::json absent = nlohmann::json::array();
  std::vector<std::string> lines;
  for (Side side : {Side::Left, Side::Right}) {
    if (settings.side && *settings.side != side) continue;
    Result<LandmarkSequence> hand = poseHandLandmarks(file.value(), side);
    if (!hand) {
      if (!settings.side) {  // both asked: a file may hold one hand only
        absent.push_back(std::string(name(side)));
        continue;
      }
      std::cerr << "Error loading " << displayName(settings.input) << ": " << hand.error() << '\n';
      return kExitBadInput;
    }
    const PoseComponent& component =
        *file.value().header.component(*poseHandComponent(file.value().header, side));
    if (component.format.size() < 4) {  // "XYC": no depth, no 3D fit
      std::cerr << "Error loading " << displayName(settings.input) << ": " << component.name
                << " has no z (point format " << component.format
                << "); fitting needs 3D landmarks\n";
      return kExitBadInput;
    }
    Result<ImageHandScale> scale = imageHandScale(hand.value(), palm_mm);
    if (!scale) {
      absent.push_back(std::string(name(side)));
      continue;
    }
    std::string line;
    nlohmann::json doc = fitDocument(scaledToWorldMetres(hand.value(), scale.value().mm_per_unit),
                                     settings, shapes, side, line);
    doc["units"] = std::string(name(LandmarkUnits::ImagePixels));
    doc["component"] = component.name;
    doc["image_scale"] = {{"mm_per_px", number(scale.value().mm_per_unit, 1e6)},
                          {"median_palm_px", number(scale.value().median_palm_units)},
                          {"palm_mm", number(palm_mm)},
                          {"frames_used", scale.value().frames_used}};
    hands.push_back(std::move(doc));
    lines.push_back(std::string(name(side)) + ": " + line);
  }
  if (hands.empty()) {
    std::cerr << "Error loading " << displayName(settings.input)
              << ": no hand with a detected frame\n";
    return kExitBadInput;
  }
  nlohmann::json out;
  out["format"] = "handshape-fit/1";
  out["input"] = settings.input;
  out["fps"] = file.value().fps;
  out["hands"] = hands;
  out["absent_hands"] = absent;
  if (const int code = writeDocument(settings, out); code != kExitOk) return code;
  for (const std::string& l : lines) std::cerr << l << '\n';
  return kExitOk;
}

}  // namespace

int runFit(const FitSettings& settings) {
  Result<std::vector<NamedHandshape>> shapes = candidateShapes(settings);
  if (!shapes) {
    std::cerr << "Error loading " << shapes.error() << '\n';
    return kExitBadInput;
  }
  if (isPoseFile(settings.input)) return runFitPose(settings, shapes.value());
  Result<LandmarkSequence> read = readLandmarksFile(settings.input);
  if (!read) {  // the message starts with the file's name
    std::cerr << "Error loading " << read.error() << '\n';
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
  const nlohmann::json out = fitDocument(sequence, settings, shapes.value(), settings.side, line);
  if (const int code = writeDocument(settings, out); code != kExitOk) return code;
  std::cerr << line << '\n';
  return kExitOk;
}

}  // namespace handshape::cli
