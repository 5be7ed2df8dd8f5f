// Nearest named handshape (docs/fitting.md, "Nearest handshape").

#include "handshape/fitting/nearest_handshape.h"

#include "handshape/formats/handshape_json.h"
#include "handshape/formats/json_text.h"
#include "handshape/library/distance.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace handshape {
Result<std::vector<NamedHandshape>> parseNamedHandshapes(std::string_view text) {
  Result<nlohmann::json> parsed = parseJson(text);
  if (!parsed) return Error{parsed.error()};
  const nlohmann::json doc = std::move(parsed).value();
  const nlohmann::json* list = &doc;
  std::string where = "";
  if (doc.is_object()) {
    if (!doc.contains("handshapes"))
      return Error{"expected an array or an object with \"handshapes\""};
    list = &doc["handshapes"];
    where = "handshapes";
  }
  if (!list->is_array())
    return Error{(where.empty() ? "top level" : where) + ": expected an array"};
  std::vector<NamedHandshape> out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    Result<Handshape> h = handshapeFromJson((*list)[i]);
    if (!h) return Error{at + ": " + h.error()};
    if (h.value().name.empty()) return Error{at + ": needs a non-empty \"name\""};
    for (const NamedHandshape& seen : out)
      if (seen.name == h.value().name) return Error{at + ": duplicate name \"" + seen.name + "\""};
    NamedHandshape shape(h.value().name, h.value().controls);
    shape.orientation = h.value().orientation;
    out.push_back(std::move(shape));
  }
  if (out.empty()) return Error{"no handshapes in the list"};
  return out;
}

double meanMovingLandmarkDistance(const HandModel& model, const HandshapeControls& a,
                                  const HandshapeControls& b) {
  return handshapeDistance(model, a, b, LandmarkSet::Moving).mean_mm;
}

double orientationAngleDeg(const HandOrientation& a, const HandOrientation& b) {
  const Mat3 relative = a.signerFromPalm().transpose() * b.signerFromPalm();
  const double c = std::clamp((relative.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) / kDegToRad;
}

double orientationDistanceDeg(const HandOrientation& a, const HandOrientation& b) {
  auto angle = [](const Vec3& u, const Vec3& v) {
    return std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0)) / kDegToRad;
  };
  return angle(a.fingers, b.fingers) + kPalmWeight * angle(a.palm, b.palm);
}

HandshapeMatcher::HandshapeMatcher(const HandModel& model,
                                   std::span<const NamedHandshape> candidates)
    : model_(model) {
  names_.reserve(candidates.size());
  landmarks_.reserve(candidates.size());
  for (const NamedHandshape& c : candidates) {
    names_.push_back(c.name);
    landmarks_.push_back(palmFrameLandmarks(model_, c.controls));
    needs_orientation_.push_back(c.needs_orientation);
    orientations_.push_back(c.orientation.value_or(HandOrientation{}));
  }
  // Groups: equal controls, at least one member oriented (U with H).
  group_.resize(candidates.size());
  grouped_.assign(candidates.size(), false);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    group_[i] = i;
    for (std::size_t j = 0; j < candidates.size(); ++j) {
      if (j == i || !(candidates[j].controls == candidates[i].controls)) continue;
      if (!candidates[i].orientation && !candidates[j].orientation) continue;
      grouped_[i] = true;
      group_[i] = std::min(group_[i], j);
    }
  }
}

std::vector<HandshapeMatch> HandshapeMatcher::nearest(const HandshapeControls& controls,
                                                      std::size_t count) const {
  return rank(controls, count, nullptr, Side::Right);
}

std::vector<HandshapeMatch> HandshapeMatcher::nearest(const HandshapeControls& controls,
                                                      std::size_t count,
                                                      const HandOrientation& orientation,
                                                      Side side) const {
  return rank(controls, count, &orientation, side);
}

std::vector<HandshapeMatch> HandshapeMatcher::rank(const HandshapeControls& controls,
                                                   std::size_t count,
                                                   const HandOrientation* orientation,
                                                   Side side) const {
  const PalmFrameLandmarks query = palmFrameLandmarks(model_, controls);
  const std::size_t n = landmarks_.size();
  // Which candidates take part: without an orientation, all but the
  // orientation-only ones (as before orientations existed); with one, per
  // group only the member nearest in orientation.
  std::vector<bool> ranked(n, true);
  std::vector<std::optional<double>> angle(n);
  if (orientation == nullptr) {
    for (std::size_t i = 0; i < n; ++i) ranked[i] = !needs_orientation_[i];
  } else {
    std::vector<std::size_t> best(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!grouped_[i]) continue;
      // The library states a right hand's orientations; a left hand's H
      // points the other way (controls/orientation.h, mirroredOrientation).
      const HandOrientation candidate =
          side == Side::Left ? mirroredOrientation(orientations_[i]) : orientations_[i];
      angle[i] = orientationDistanceDeg(*orientation, candidate);
      std::size_t& b = best[group_[i]];
      if (b == n || *angle[i] < *angle[b]) b = i;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (grouped_[i]) ranked[i] = best[group_[i]] == i;
  }
  std::vector<double> distance(n);
  std::vector<std::size_t> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!ranked[i]) continue;
    distance[i] = handshapeDistance(query, landmarks_[i]).mean_mm;
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
  order.resize(std::min(count, order.size()));
  std::vector<HandshapeMatch> out;
  out.reserve(order.size());
  for (std::size_t i : order) {
    HandshapeMatch m;
    m.index = i;
    m.name = names_[i];
    m.distance_mm = distance[i];
    m.orientation_deg = angle[i];
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace handshape
