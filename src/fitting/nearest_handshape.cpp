// Nearest named handshape (docs/fitting.md, "Nearest handshape").

#include "handshape/fitting/nearest_handshape.h"

#include "handshape/formats/handshape_json.h"
#include "handshape/formats/json_text.h"
#include "handshape/library/distance.h"

#include <algorithm>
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
    out.push_back({h.value().name, h.value().controls});
  }
  if (out.empty()) return Error{"no handshapes in the list"};
  return out;
}

double meanMovingLandmarkDistance(const HandModel& model, const HandshapeControls& a,
                                  const HandshapeControls& b) {
  return handshapeDistance(model, a, b, LandmarkSet::Moving).mean_mm;
}

HandshapeMatcher::HandshapeMatcher(const HandModel& model,
                                   std::span<const NamedHandshape> candidates)
    : model_(model) {
  names_.reserve(candidates.size());
  landmarks_.reserve(candidates.size());
  for (const NamedHandshape& c : candidates) {
    names_.push_back(c.name);
    landmarks_.push_back(palmFrameLandmarks(model_, c.controls));
  }
}

std::vector<HandshapeMatch> HandshapeMatcher::nearest(const HandshapeControls& controls,
                                                      std::size_t count) const {
  const PalmFrameLandmarks query = palmFrameLandmarks(model_, controls);
  std::vector<double> distance(landmarks_.size());
  for (std::size_t i = 0; i < landmarks_.size(); ++i)
    distance[i] = handshapeDistance(query, landmarks_[i]).mean_mm;
  std::vector<std::size_t> order(landmarks_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
  order.resize(std::min(count, order.size()));
  std::vector<HandshapeMatch> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back({i, names_[i], distance[i]});
  return out;
}

}  // namespace handshape
