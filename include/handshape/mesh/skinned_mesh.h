#pragma once
// A skinned triangle mesh of the hand, bound to the 16 bodies (model/digits.h).
// The shared vocabulary of the mesh builder, the renderers and the exporters.
// Bind pose: the neutral handshape (default HandshapeControls) of the model
// it was built for, right hand, palm frame, millimetres.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace handshape {

struct SkinnedMesh {
  /// Bind-pose vertex positions, palm frame, mm.
  std::vector<Eigen::Vector3f> positions;
  /// Bind-pose unit normals, one per vertex.
  std::vector<Eigen::Vector3f> normals;
  /// Counter-clockwise triangles seen from outside (outward normals).
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// Up to four influencing bodies per vertex (Body indices, 0..15); unused
  /// slots are 0 with weight 0.
  std::vector<std::array<std::uint8_t, 4>> joints;
  /// Skin weights matching `joints`; non-negative, summing to 1.
  std::vector<std::array<float, 4>> weights;
  /// Optional, per vertex 0..1: how much of the vertex lies on a nail plate
  /// (1 on the nail, 0 on skin, smooth in between), for the material
  /// (mesh/hand_look.h). Empty: all skin.
  std::vector<float> nail;

  std::size_t vertexCount() const { return positions.size(); }
};

}  // namespace handshape
