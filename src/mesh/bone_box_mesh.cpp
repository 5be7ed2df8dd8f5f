#include "handshape/mesh/bone_box_mesh.h"

#include "handshape/kinematics/forward_kinematics.h"

#include <algorithm>

namespace handshape {
namespace {

// Appends an axis-aligned box [lo, hi] (in `frame`'s coordinates) as six
// flat faces. `weights_at(local_z)` gives the vertex influences.
template <class Influence>
void appendBox(SkinnedMesh& mesh, const Transform& frame, const Vec3& lo, const Vec3& hi,
               Influence influence) {
  const Vec3 centre = (lo + hi) / 2;
  const Vec3 half = (hi - lo) / 2;
  for (int k = 0; k < 3; ++k) {
    for (int sign : {-1, 1}) {
      // Tangents u, v with u × v = the outward normal, so the corners in the
      // order (-,-), (+,-), (+,+), (-,+) run counter-clockwise from outside.
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const int u = sign > 0 ? a : b, v = sign > 0 ? b : a;
      Vec3 normal = Vec3::Zero();
      normal[k] = sign;
      const auto first = static_cast<std::uint32_t>(mesh.positions.size());
      for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Vec3 p = centre;
        p[k] += sign * half[k];
        p[u] += su * half[u];
        p[v] += sv * half[v];
        mesh.positions.push_back(frame.apply(p).cast<float>());
        mesh.normals.push_back((frame.rotation * normal).cast<float>());
        const auto [joints, weights] = influence(p.z() <= lo.z());
        mesh.joints.push_back(joints);
        mesh.weights.push_back(weights);
      }
      mesh.triangles.push_back({first, first + 1, first + 2});
      mesh.triangles.push_back({first, first + 2, first + 3});
    }
  }
}

using Influence = std::pair<std::array<std::uint8_t, 4>, std::array<float, 4>>;

}  // namespace

SkinnedMesh boneBoxMesh(const HandModel& model) {
  HandPose bind;
  poseFromControls(model, HandshapeControls{}, bind);
  SkinnedMesh mesh;

  // Palm slab: wrist crease to the mean knuckle height, index to pinky.
  {
    double top = 0;
    for (Finger f : kFingers) top += model.finger(f).mcp_position.z() / kFingerCount;
    const FingerGeometry& index_finger = model.finger(Finger::Index);
    const FingerGeometry& pinky = model.finger(Finger::Pinky);
    const double thick = 0.25 * model.handBreadth();
    const Vec3 lo(-thick / 2, pinky.mcp_position.y() - pinky.width_pip / 2, 0);
    const Vec3 hi(thick / 2, index_finger.mcp_position.y() + index_finger.width_pip / 2, top);
    appendBox(mesh, bind.bodies[0], lo, hi, [](bool) {
      return Influence{{0, 0, 0, 0}, {1, 0, 0, 0}};
    });
  }

  const double thumb_width = 0.9 * model.finger(Finger::Index).width_pip;
  for (int b = 1; b < kBodyCount; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    const Transform& frame = bind.bodies[bi];
    // The bone runs to the child's joint, or to the tip for a distal body.
    Vec3 end;
    const auto child = std::find(kBodyParents.begin(), kBodyParents.end(), b);
    if (child != kBodyParents.end()) {
      end = bind.bodies[static_cast<std::size_t>(child - kBodyParents.begin())].translation;
    } else {
      const int digit = (b - 1) / 3;  // 0 thumb .. 4 pinky
      end = bind.landmarks[static_cast<std::size_t>(4 + 4 * digit)];
    }
    const double length = (end - frame.translation).norm();
    double width = thumb_width;
    if (b >= 4) {
      const FingerGeometry& g = model.finger(static_cast<Finger>((b - 4) / 3));
      width = (b - 4) % 3 == 0 ? g.width_pip : g.width_dip;
    }
    const double thick = 0.8 * width;
    const auto self = static_cast<std::uint8_t>(b);
    const auto parent = static_cast<std::uint8_t>(kBodyParents[bi]);
    appendBox(mesh, frame, Vec3(-thick / 2, -width / 2, 0), Vec3(thick / 2, width / 2, length),
              [&](bool proximal) {
                if (proximal) return Influence{{self, parent, 0, 0}, {0.5f, 0.5f, 0, 0}};
                return Influence{{self, 0, 0, 0}, {1, 0, 0, 0}};
              });
  }
  return mesh;
}

}  // namespace handshape
