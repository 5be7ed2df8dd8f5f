// Builds the skinned hand surface (see hand_mesh.h and docs/rendering.md).

#include "handshape/mesh/hand_mesh.h"

#include "handshape/core/assert.h"
#include "handshape/skinning/skinning.h"

#include "decimate.h"
#include "hand_field.h"
#include "marching_tetrahedra.h"
#include <algorithm>
#include <cmath>
#include <meshoptimizer.h>
#include <numeric>

namespace handshape {
namespace {

using mesh_detail::HandField;
using mesh_detail::kPalmPart;
using mesh_detail::kPartCount;

// The sculpt pose: thumb abducted and a little out of the palm plane, the
// fingers a little apart, everything straight (a relaxed rigging pose). In
// the neutral handshape the adducted thumb lies inside the index finger's
// volume and the fingers nearly touch, so primitives placed there would fuse.
HandshapeControls sculptControls() {
  HandshapeControls c;
  c.thumb.spread = 40;
  c.thumb.bend = 20;
  c.finger(Finger::Index).spread = -6;
  c.finger(Finger::Ring).spread = 4;
  c.finger(Finger::Pinky).spread = 10;
  return c;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Weights of a surface point (docs/rendering.md, "Weights"):
// 1. ownership: which part the point belongs to, from the parts' own field
//    values: digits compete sharply with each other (1.5 mm), the palm and
//    the nearest digit softly (palmSoftness), which spreads the webs;
// 2. along each digit, the weight passes from parent to child across each
//    joint with a smoothstep over the joint's half-width, measured along the
//    child's bone axis;
// 3. the thenar eminence, part of the palm, partly follows the thumb's
//    metacarpal: kThenarFollow of the palm's weight where the skin is the
//    thenar's, passing in over the metacarpal's proximal half.
std::array<double, kBodyCount> surfaceWeights(const HandField& field, const Vec3& p) {
  const std::array<double, kPartCount> d = field.partValues(p);
  int nearest = 1;
  for (int k = 2; k < kPartCount; ++k)
    if (d[static_cast<std::size_t>(k)] < d[static_cast<std::size_t>(nearest)]) nearest = k;
  const double digit_min = d[static_cast<std::size_t>(nearest)];
  constexpr double kDigitSoftness = 1.5;  // mm
  std::array<double, kPartCount> share{};
  double share_sum = 0;
  for (int k = 1; k < kPartCount; ++k) {
    const double t =
        std::clamp(1.0 - (d[static_cast<std::size_t>(k)] - digit_min) / kDigitSoftness, 0.0, 1.0);
    share[static_cast<std::size_t>(k)] = t * t;
    share_sum += t * t;
  }
  const double m = std::min(d[kPalmPart], digit_min);
  const double soft = field.palmSoftness(nearest);
  const double up = std::pow(std::clamp(1.0 - (d[kPalmPart] - m) / soft, 0.0, 1.0), 2);
  const double ud = std::pow(std::clamp(1.0 - (digit_min - m) / soft, 0.0, 1.0), 2);
  const double palm_share = up / (up + ud);

  std::array<double, kBodyCount> w{};
  // Without it a thumb brought across the palm (4, B) rose out of a thenar
  // left behind in the sculpt pose; with it MediaPipe detects 70 of the
  // library's 71 handshapes instead of 69 (docs/mediapipe-check.md).
  constexpr double kThenarFollow = 0.6;
  constexpr double kThenarSoftness = 4.0;  // mm
  const HandPose& pose = field.pose();     // the sculpt pose
  const Transform& meta = pose.bodies[index(Body::ThumbMetacarpal)];
  const double half_meta =
      0.5 * (pose.bodies[index(Body::ThumbProximal)].translation - meta.translation).norm();
  const double thenar = std::pow(
      std::clamp(1.0 - (field.thenarValue(p) - d[kPalmPart]) / kThenarSoftness, 0.0, 1.0), 2);
  const double follow = palm_share * kThenarFollow * thenar *
                        smoothstep(0.0, half_meta, meta.rotation.col(2).dot(p - meta.translation));
  w[0] += palm_share - follow;
  w[index(Body::ThumbMetacarpal)] += follow;
  for (int k = 1; k < kPartCount; ++k) {
    const double s = (1.0 - palm_share) * share[static_cast<std::size_t>(k)] / share_sum;
    if (s <= 0) continue;
    const auto& joints = field.joints(k);
    std::array<double, 3> f{};
    for (std::size_t j = 0; j < 3; ++j) {
      const Transform& child = pose.bodies[static_cast<std::size_t>(joints[j].child)];
      const double along = child.rotation.col(2).dot(p - child.translation);
      f[j] = smoothstep(joints[j].centre - joints[j].half_width,
                        joints[j].centre + joints[j].half_width, along);
    }
    w[static_cast<std::size_t>(joints[0].parent)] += s * (1 - f[0]);
    w[static_cast<std::size_t>(joints[0].child)] += s * f[0] * (1 - f[1]);
    w[static_cast<std::size_t>(joints[1].child)] += s * f[0] * f[1] * (1 - f[2]);
    w[static_cast<std::size_t>(joints[2].child)] += s * f[0] * f[1] * f[2];
  }
  return w;
}

// The four largest weights, dropping any under 1% (renormalised), ordered by
// body so that vertices with the same influences compare equal.
void packWeights(const std::array<double, kBodyCount>& w, std::array<std::uint8_t, 4>& joints,
                 std::array<float, 4>& weights) {
  std::array<int, kBodyCount> order{};
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + 4, order.end(), [&](int a, int b) {
    return w[static_cast<std::size_t>(a)] > w[static_cast<std::size_t>(b)];
  });
  std::array<std::pair<int, double>, 4> kept{};
  int n = 0;
  double sum = 0;
  for (int i = 0; i < 4; ++i) {
    const int b = order[static_cast<std::size_t>(i)];
    const double v = w[static_cast<std::size_t>(b)];
    if (v < 0.01) continue;
    kept[static_cast<std::size_t>(n++)] = {b, v};
    sum += v;
  }
  HANDSHAPE_ASSERT(n > 0, "a vertex has at least one weight >= 1%");
  // Insertion sort by body (n <= 4; std::sort here trips GCC 12's
  // -Warray-bounds false positive under the sanitizers).
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && kept[static_cast<std::size_t>(j)].first <
                                 kept[static_cast<std::size_t>(j - 1)].first;
         --j)
      std::swap(kept[static_cast<std::size_t>(j)], kept[static_cast<std::size_t>(j - 1)]);
  joints = {0, 0, 0, 0};
  weights = {0, 0, 0, 0};
  float total = 0;
  for (int i = 0; i < n; ++i) {
    joints[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(kept[static_cast<std::size_t>(i)].first);
    weights[static_cast<std::size_t>(i)] =
        static_cast<float>(kept[static_cast<std::size_t>(i)].second / sum);
    total += weights[static_cast<std::size_t>(i)];
  }
  weights[0] += 1.0f - total;  // exact sum in float
}

}  // namespace

bool HandMeshSettings::isValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why != nullptr) *why = m;
    return false;
  };
  if (!(std::isfinite(cell_mm) && cell_mm >= 0.3 && cell_mm <= 5))
    return fail("cell_mm must be between 0.3 and 5 mm");
  if (!(std::isfinite(edge_mm) && edge_mm >= 0 && edge_mm <= 10))
    return fail("edge_mm must be between 0 and 10 mm");
  if (!(std::isfinite(forearm_per_hl) && forearm_per_hl >= 0 && forearm_per_hl <= 1))
    return fail("forearm_per_hl must be between 0 and 1");
  return true;
}

HandPose bindPose(const HandModel& model, Side side) {
  HandPose pose;
  poseFromControls(model, HandshapeControls{}, pose, nullptr, {.side = side});
  return pose;
}

Result<HandMesh> buildHandMesh(const HandModel& model, const HandMeshSettings& settings) {
  std::string why;
  if (!settings.isValid(&why)) return Error{"invalid hand mesh settings: " + why};

  HandPose sculpt;
  poseFromControls(model, sculptControls(), sculpt);
  const HandField field(model, sculpt, settings.forearm_per_hl);

  // Polygonise. The field's gradient stays below ~1.6 (flattened tubes,
  // the elliptic wrist), so 2 is a safe Lipschitz bound for the narrow band.
  const mesh_detail::SampleGrid grid =
      mesh_detail::sampleField([&](const Vec3& p) { return field.value(p); }, field.lower(),
                               field.upper(), settings.cell_mm, 2.0);
  mesh_detail::TriangleSoup soup = mesh_detail::marchingTetrahedra(grid);

  if (settings.edge_mm > 0)
    mesh_detail::decimate(soup.positions, soup.triangles,
                          {.target_edge = settings.edge_mm, .max_edge = 2.0 * settings.edge_mm});
  std::vector<std::uint32_t> indices(3 * soup.triangles.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t)
    for (std::size_t c = 0; c < 3; ++c) indices[3 * t + c] = soup.triangles[t][c];
  // Vertex-cache order for renderers (meshoptimizer, Debian libmeshoptimizer-dev).
  meshopt_optimizeVertexCache(indices.data(), indices.data(), indices.size(),
                              soup.positions.size());
  std::vector<std::uint32_t> remap(soup.positions.size());
  const std::size_t vertex_count = meshopt_optimizeVertexFetchRemap(
      remap.data(), indices.data(), indices.size(), soup.positions.size());

  HandMesh out;
  SkinnedMesh& mesh = out.skin;
  mesh.positions.resize(vertex_count);
  mesh.normals.resize(vertex_count);
  mesh.joints.resize(vertex_count);
  mesh.weights.resize(vertex_count);
  mesh.nail.resize(vertex_count);
  std::vector<Vec3> sculpt_positions(vertex_count);
  for (std::size_t i = 0; i < soup.positions.size(); ++i)
    if (remap[i] != ~0u) sculpt_positions[remap[i]] = soup.positions[i];
  mesh.triangles.resize(indices.size() / 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::size_t c = 0; c < 3; ++c) mesh.triangles[t][c] = remap[indices[3 * t + c]];

  for (std::size_t i = 0; i < vertex_count; ++i) {
    Vec3 p = sculpt_positions[i];
    // One Newton step onto the smooth surface (the polygonisation lies on
    // its piecewise-linear interpolant, up to ~0.1 mm off).
    const Vec3 n = field.normal(p);
    p -= field.value(p) * n;
    mesh.positions[i] = p.cast<float>();
    mesh.normals[i] = field.normal(p).cast<float>();
    mesh.nail[i] = static_cast<float>(field.nail(p));
    packWeights(surfaceWeights(field, p), mesh.joints[i], mesh.weights[i]);
  }

  // From the sculpt pose to the bind pose (the neutral handshape).
  sortVerticesForSkinning(mesh);
  const Skinner to_bind(mesh, sculpt);
  SkinnedVertices bound;
  to_bind.skin(bindPose(model, Side::Right), bound);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    mesh.positions[i] = bound.positionAt(i);
    mesh.normals[i] = bound.normalAt(i).normalized();
  }
  if (settings.side == Side::Left) return mirrored(out);
  return out;
}

HandMesh mirrored(const HandMesh& in) {
  HandMesh out;
  out.skin = mirrored(in.skin);
  out.side = in.side == Side::Right ? Side::Left : Side::Right;
  return out;
}

SkinnedMesh mirrored(const SkinnedMesh& in) {
  SkinnedMesh out = in;
  for (auto& p : out.positions) p.y() = -p.y();
  for (auto& n : out.normals) n.y() = -n.y();
  for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

void sortVerticesForSkinning(SkinnedMesh& mesh) {
  const std::size_t n = mesh.vertexCount();
  HANDSHAPE_ASSERT(mesh.nail.empty() || mesh.nail.size() == n,
                   "nail coverage needs one value per vertex");
  auto key = [&](std::size_t i) {
    // Influences with a positive weight, by body; unused slots sort last.
    std::array<int, 4> k{99, 99, 99, 99};
    int c = 0;
    for (std::size_t s = 0; s < 4; ++s)
      if (mesh.weights[i][s] > 0) k[static_cast<std::size_t>(c++)] = mesh.joints[i][s];
    std::sort(k.begin(), k.end());
    return std::pair{c, k};
  };
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<std::uint32_t> new_index(n);
  for (std::size_t i = 0; i < n; ++i) new_index[order[i]] = static_cast<std::uint32_t>(i);
  auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t i = 0; i < n; ++i) v[i] = copy[order[i]];
  };
  permute(mesh.positions);
  permute(mesh.normals);
  permute(mesh.joints);
  permute(mesh.weights);
  if (!mesh.nail.empty()) permute(mesh.nail);
  for (auto& t : mesh.triangles)
    for (auto& v : t) v = new_index[v];
}

}  // namespace handshape
