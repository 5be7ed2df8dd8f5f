#pragma once
// Skinning: moves a SkinnedMesh from its bind pose to a HandPose
// (docs/rendering.md, "Skinning"). Dual-quaternion skinning (Kavan et al.
// 2007) is the default: it blends rigid motions, not matrices, so a joint
// bent to 120 degrees keeps its volume and a twisted thumb does not collapse
// ("candy wrapper"), where linear blend skinning loses both. Linear blend is
// kept for comparison and for clients that only do LBS.
//
// The Skinner copies the mesh into a structure-of-arrays layout split into
// runs of vertices with the same influencing bodies (see
// sortVerticesForSkinning); per pose it computes one transform per body and
// streams each run through a vectorised loop.

#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/digits.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace handshape {

enum class SkinningMethod {
  DualQuaternion,  ///< Kavan et al. 2007; rigid, volume-preserving blends
  LinearBlend,     ///< blended matrices; cheaper, collapses at large bends
};

/// Skinned vertex streams, structure of arrays: stream c holds coordinate c
/// of every vertex, in mesh order. Millimetres, world frame of the pose.
struct SkinnedVertices {
  std::array<std::vector<float>, 3> position;
  std::array<std::vector<float>, 3> normal;  ///< unit length

  std::size_t size() const { return position[0].size(); }
  Eigen::Vector3f positionAt(std::size_t i) const {
    return {position[0][i], position[1][i], position[2][i]};
  }
  Eigen::Vector3f normalAt(std::size_t i) const {
    return {normal[0][i], normal[1][i], normal[2][i]};
  }
};

/// Per-body skinning transform: world-from-bind of one body, as a rotation
/// quaternion (unit) and a translation, single precision.
struct BodyMotion {
  Eigen::Vector4f rotation_wxyz;
  Eigen::Vector3f translation;
};

/// Skin motion of every body: pose_b · bind_b⁻¹.
std::array<BodyMotion, kBodyCount> bodyMotions(const HandPose& bind, const HandPose& pose);

class Skinner {
 public:
  /// Binds `mesh`, whose positions and normals are given in `bind`. Asserts
  /// the SkinnedMesh contract (sizes, joint indices < 16).
  Skinner(const SkinnedMesh& mesh, const HandPose& bind);

  std::size_t vertexCount() const { return count_; }
  /// Number of runs of vertices sharing their influences (1 per vertex at
  /// worst; a sorted hand mesh has a few hundred).
  std::size_t runCount() const { return runs_.size(); }

  /// Skins every vertex into `out` (resized as needed; reuse it across poses
  /// to avoid allocation).
  void skin(const HandPose& pose, SkinnedVertices& out,
            SkinningMethod method = SkinningMethod::DualQuaternion) const;

 private:
  struct Run {
    std::uint32_t begin, end;
    std::uint8_t count;  // active influences, 1..4
    std::array<std::uint8_t, 4> bodies;
  };
  std::size_t count_ = 0;
  HandPose bind_;
  std::array<std::vector<float>, 3> position_;
  std::array<std::vector<float>, 3> normal_;
  std::array<std::vector<float>, 4> weight_;  // by slot, matching Run::bodies
  std::vector<Run> runs_;
};

}  // namespace handshape
