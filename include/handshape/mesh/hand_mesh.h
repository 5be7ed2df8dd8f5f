#pragma once
// A procedural, skinned hand surface built from the model's geometry
// (docs/rendering.md, "Mesh"). The surface is the zero level set of a smooth
// implicit function made of per-bone primitives (tapered phalanges with
// knuckles, pads and nails; a palm slab with thenar and hypothenar eminences;
// a wrist), polygonised with marching tetrahedra (closed and manifold by
// construction) and decimated by edge collapses that keep it so. Every size is a fraction of
// the model's hand length HL or breadth HB (or of a finger's own joint
// widths), so the mesh follows the hand size.
//
// The primitives are placed in a relaxed "sculpt" pose (thumb abducted,
// fingers slightly apart) so that neighbouring digits do not fuse, and the
// weights are computed there; the vertices are then skinned to the bind pose
// (the neutral handshape) that SkinnedMesh promises.

#include "handshape/controls/controls.h"
#include "handshape/core/result.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/hand_model.h"

#include <cstdint>
#include <string>
#include <vector>

namespace handshape {

/// How the hand surface is built. Defaults give ~15k vertices for the
/// standard hand; sources and reasons for the shape numbers are in
/// docs/rendering.md.
struct HandMeshSettings {
  /// Side of the mesh. A left mesh is the exact mirror of the right one
  /// (y -> -y, winding reversed); its bind pose is the neutral handshape posed
  /// with Side::Left, the same mirror the kinematics applies (docs/conventions.md, "Left hand").
  Side side = Side::Right;
  /// Edge of the polygonisation grid, mm. Smaller shows finer detail (nail
  /// edges, creases) at the cost of build time (roughly cubic) and vertices.
  double cell_mm = 2.0;
  /// Edges shorter than this are collapsed after polygonisation, mm; 0 keeps
  /// the raw marching-tetrahedra surface (about ten times more triangles).
  double edge_mm = 1.6;
  /// Length of the forearm stub below the wrist crease, as a fraction of HL.
  double forearm_per_hl = 0.30;

  [[nodiscard]] bool isValid(std::string* why) const;
};

/// The built hand: the shared SkinnedMesh (with its nail coverage) and the
/// side it is bound for.
struct HandMesh {
  SkinnedMesh skin;
  Side side = Side::Right;
};

/// The neutral handshape posed for `side`: the pose in which `HandMesh::skin`
/// is bound (positions and normals are given in it).
HandPose bindPose(const HandModel& model, Side side);

/// Builds the hand surface for `model`. Fails only on invalid settings.
Result<HandMesh> buildHandMesh(const HandModel& model, const HandMeshSettings& settings = {});

/// The mirror image of a mesh through the palm's x-z plane (y -> -y, normals
/// mirrored, triangle winding reversed so they stay counter-clockwise from
/// outside). Weights are unchanged. Mirroring twice gives the input back.
HandMesh mirrored(const HandMesh& mesh);
/// The same for a bare SkinnedMesh (the glTF writer's other-side export).
SkinnedMesh mirrored(const SkinnedMesh& mesh);

/// Reorders vertices (and renumbers triangles) so that vertices with the same
/// set of influencing bodies are contiguous. The skinner processes each such
/// run with its bodies' transforms loaded once, so this is what makes skinning
/// fast; meshes from elsewhere work unsorted, only slower. The nail coverage,
/// if any, is permuted alongside.
void sortVerticesForSkinning(SkinnedMesh& mesh);

}  // namespace handshape
