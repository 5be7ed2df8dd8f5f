#include "handshape/fitting/fit_json.h"

#include "handshape/controls/orientation.h"
#include "handshape/core/assert.h"
#include "handshape/core/math.h"
#include "handshape/core/statistics.h"
#include "handshape/formats/handshape_json.h"

#include <cmath>
#include <utility>

namespace handshape {
namespace {

using nlohmann::json;

std::string_view residualName(FitResidual r) {
  return r == FitResidual::Positions ? "positions" : "bone_directions";
}

json number(double v, double scale = 1000.0) {
  return std::round(v * scale) / scale;  // keep the JSON readable: 0.001 units
}

json optionalNumber(const std::optional<double>& v) { return v ? json(number(*v)) : json(nullptr); }

json wristJson(const WristAngles& w, bool rotation_known) {
  return {{"flexion", number(w.flexion)},
          {"deviation", number(w.deviation)},
          {"forearm_rotation", rotation_known ? json(number(w.forearm_rotation)) : json(nullptr)}};
}

// The arm's reading of a frame (docs/fitting.md, "Orientation from the arm";
// docs/file_formats.md, "handshape-fit/1").
json armJson(const ArmFit& arm) {
  json j;
  j["wrist"] = wristJson(arm.wrist, arm.forearm_rotation_known);
  j["wrist_unclamped"] = wristJson(arm.unclamped, arm.forearm_rotation_known);
  j["clamped"] = arm.clamped;
  j["forearm_rotation_known"] = arm.forearm_rotation_known;
  j["elbow_bend_deg"] = optionalNumber(arm.elbow_bend_deg);
  j["signer_frame"] = std::string(name(arm.signer_frame));
  const Vec3& f = arm.orientation.fingers;
  const Vec3& p = arm.orientation.palm;
  j["orientation"] = {{"fingers", {number(f.x(), 1e4), number(f.y(), 1e4), number(f.z(), 1e4)}},
                      {"fingers_name", directionName(f)},
                      {"palm", {number(p.x(), 1e4), number(p.y(), 1e4), number(p.z(), 1e4)}},
                      {"palm_name", directionName(p)}};
  return j;
}

json frameJson(std::size_t index, const HandFit& fit, const HandModel& model, Side side,
               const std::vector<HandshapeMatch>& matches) {
  json j;
  j["frame"] = index;
  const FitReport& r = fit.report;
  json report;
  report["termination"] = std::string(name(r.termination));
  report["message"] = r.message;
  report["iterations"] = r.iterations;
  report["start"] = std::string(name(r.start));
  report["initial_cost"] = number(r.initial_cost);
  report["final_cost"] = number(r.final_cost);
  json residuals = json::array();
  for (const std::optional<double>& d : r.residual_mm) residuals.push_back(optionalNumber(d));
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
  json nearest = json::array();
  for (const HandshapeMatch& m : matches) {
    json n = {{"name", m.name}, {"distance_mm", number(m.distance_mm)}};
    if (m.orientation_deg) n["orientation_deg"] = number(*m.orientation_deg);
    nearest.push_back(std::move(n));
  }
  j["nearest"] = nearest;
  return j;
}

// Runs of consecutive frames with the same nearest handshape: the sequence of
// shapes a transcriber reads off a video (fingerspelling: one run per held
// letter, short runs between them for the transitions). A frame without a
// fit ends a run. Every run is listed; "frames" lets a reader drop the short.
// The median is over the written (rounded) distances.
json segmentsJson(const json& frames) {
  json segments = json::array();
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
    const json& f = frames[i];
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

json summaryJson(const FitSummary& s) {
  json j = {{"frames", s.frames},
            {"fitted", s.fitted},
            {"median_of_frame_median_residual_mm", number(s.median_of_frame_median_residual_mm)},
            {"median_of_frame_p95_residual_mm", number(s.median_of_frame_p95_residual_mm)},
            {"p95_of_frame_p95_residual_mm", number(s.p95_of_frame_p95_residual_mm)}};
  if (s.arm_frames > 0)
    j["arm"] = {{"frames", s.arm_frames},
                {"clamped", s.arm_clamped},
                {"forearm_rotation_known", s.arm_forearm_rotation_known},
                {"median_flexion", optionalNumber(s.median_flexion)},
                {"median_deviation", optionalNumber(s.median_deviation)},
                {"median_forearm_rotation", optionalNumber(s.median_forearm_rotation)}};
  return j;
}

}  // namespace

std::string_view name(FitSideSource s) {
  switch (s) {
    case FitSideSource::Flag:
      return "flag";
    case FitSideSource::File:
      return "file";
    case FitSideSource::Inferred:
      return "inferred";
  }
  return "unknown";
}

std::string_view name(PalmOffsetSource s) {
  switch (s) {
    case PalmOffsetSource::Tracker:
      return "tracker";
    case PalmOffsetSource::None:
      return "none";
    case PalmOffsetSource::Calibrated:
      return "calibrated";
  }
  return "unknown";
}

FitSummary summarizeFits(std::span<const HandFit> fits) {
  FitSummary s;
  s.frames = fits.size();
  std::vector<double> medians, p95s, flexions, deviations, rotations;
  for (const HandFit& fit : fits) {
    if (!fit.report.usable()) continue;
    ++s.fitted;
    medians.push_back(fit.report.medianResidualMm());
    p95s.push_back(fit.report.percentileResidualMm(0.95));
    if (const std::optional<ArmFit>& arm = fit.arm) {
      ++s.arm_frames;
      if (arm->clamped) ++s.arm_clamped;
      flexions.push_back(arm->unclamped.flexion);
      deviations.push_back(arm->unclamped.deviation);
      if (arm->forearm_rotation_known) rotations.push_back(arm->unclamped.forearm_rotation);
    }
  }
  s.median_of_frame_median_residual_mm = percentile(medians, 0.5);
  s.median_of_frame_p95_residual_mm = percentile(p95s, 0.5);
  s.p95_of_frame_p95_residual_mm = percentile(p95s, 0.95);
  s.arm_forearm_rotation_known = rotations.size();
  auto median = [](const std::vector<double>& v) {
    return v.empty() ? std::nullopt : std::optional<double>(percentile(v, 0.5));
  };
  s.median_flexion = median(flexions);
  s.median_deviation = median(deviations);
  s.median_forearm_rotation = median(rotations);
  return s;
}

json fitJson(const FitRecord& record, const HandModel& model) {
  HANDSHAPE_ASSERT(record.nearest.size() == record.fits.size(),
                   "fitJson: one list of nearest candidates per fit");
  json out;
  out["format"] = "handshape-fit/1";
  out["input"] = record.input;
  out["units"] = std::string(name(record.image ? LandmarkUnits::ImagePixels : record.units));
  out["hand"] = std::string(name(record.side));
  out["hand_from"] = std::string(name(record.side_from));
  if (record.file_handedness) out["file_handedness"] = std::string(name(*record.file_handedness));
  out["residual"] = std::string(residualName(record.residual));
  out["hand_model_length_mm"] = model.handLength();
  json offsets = json::array();
  for (const Vec3& o : record.palm_offsets_per_hl)
    offsets.push_back({number(o.x(), 1e5), number(o.y(), 1e5), number(o.z(), 1e5)});
  out["palm_offsets"] = {{"from", std::string(name(record.palm_offsets_from))},
                         {"per_hand_length", offsets}};
  json list = json::array();
  for (std::size_t i = 0; i < record.fits.size(); ++i)
    list.push_back(frameJson(i, record.fits[i], model, record.side, record.nearest[i]));
  out["summary"] = summaryJson(summarizeFits(record.fits));
  out["segments"] = segmentsJson(list);
  out["frames"] = list;
  if (record.image) {
    const FitImageScale& image = *record.image;
    out["component"] = image.component;
    out["image_scale"] = {{"mm_per_px", number(image.scale.mm_per_unit, 1e6)},
                          {"median_palm_px", number(image.scale.median_palm_units)},
                          {"palm_mm", number(image.palm_mm)},
                          {"frames_used", image.scale.frames_used}};
  }
  return out;
}

json fitPoseJson(const std::string& input, double fps, std::span<const FitRecord> hands,
                 std::span<const Side> absent_hands, const HandModel& model) {
  json list = json::array();
  for (const FitRecord& hand : hands) list.push_back(fitJson(hand, model));
  json absent = json::array();
  for (Side side : absent_hands) absent.push_back(std::string(name(side)));
  json out;
  out["format"] = "handshape-fit/1";
  out["input"] = input;
  out["fps"] = fps;
  out["hands"] = list;
  out["absent_hands"] = absent;
  return out;
}

}  // namespace handshape
