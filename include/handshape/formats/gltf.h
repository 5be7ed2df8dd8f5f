#pragma once
// glTF 2.0 / GLB export of the skinned hand (docs/file_formats.md, "glTF").
//
// The document has one joint node per body (names as model/digits.h, TRS
// from the model: a joint's translation is its joint centre in the parent
// body's frame, its rotation the body's rotation relative to the parent, rest
// rotations included), a skin over the 16 joints with inverse bind matrices of
// the bind pose (the neutral handshape), and, given a SkinnedMesh, a skinned
// mesh node at the scene root with an identity transform (the glTF rule: only
// the joints move a skinned mesh). A sequence adds one animation: a rotation
// channel per joint, all sharing one time accessor, LINEAR (slerp) between
// samples of the sequence's control interpolation (or STEP for step
// sequences), quaternions kept in one hemisphere from key to key.
//
// Axes and units: glTF is Y-up, metres; the palm frame maps to it by
// palmToYUp() (formats/axes.h): fingers up +Y, palm facing +Z, thumb +X.
//
// tinygltf (Debian libtinygltf-dev) writes the file; it stays out of this
// header.

#include "handshape/core/result.h"
#include "handshape/formats/axes.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/mesh/hand_look.h"
#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <string>

namespace handshape {

/// An sRGB colour of mesh/hand_look.h in linear RGB, as glTF's colours are.
inline std::array<double, 3> linearColor(const look::Rgb& srgb) {
  auto channel = [&](std::size_t c) { return static_cast<double>(look::srgbToLinear(srgb[c])); };
  return {channel(0), channel(1), channel(2)};
}

/// Settings of the glTF writer.
struct GltfSettings {
  bool binary = true;  ///< GLB (true) or .gltf JSON with the buffer embedded as a data URI
  /// Samples per second of the sequence's animation, on top of every key
  /// time (animationTimes). > 0.
  double fps = 30.0;
  /// The side `mesh` is bound in. SkinnedMesh's contract is a right hand; a
  /// mirrored mesh (the mesh module's mirrored()) is bound as a left hand.
  /// When it differs from the exported hand the writer mirrors the mesh
  /// (y → -y, normals mirrored, winding reversed).
  Side mesh_side = Side::Right;
  /// Animation name; empty = the sequence's name, or "handshape_sequence".
  std::string animation_name{};
  /// Colours of the skin and of the nails, linear RGB in [0, 1]. Default:
  /// the look every picture of the hand shares (mesh/hand_look.h). A mesh
  /// with nail coverage is written with per-vertex colours (COLOR_0, the two
  /// blended by look::nailShare) under a white base colour, so that any glTF
  /// viewer shows the nails; a mesh without has the skin as base colour.
  std::array<double, 3> skin_color = linearColor(look::kSkinSrgb);
  std::array<double, 3> nail_color = linearColor(look::kNailSrgb);
};

/// A glTF file's bytes (GLB or JSON text).
struct GltfFile {
  std::string bytes;
};

/// The hand posed as `handshape` (joint TRS posed, skin bound in the neutral
/// pose). `mesh` may be null for a skeleton without a mesh; otherwise it must
/// be bound to this model's neutral pose. Errors name a bad mesh vertex
/// ("mesh vertex 12: weights sum to 0"); the writer never produces a file the
/// Khronos validator rejects.
Result<GltfFile> gltfFromHandshape(const HandModel& model, const Handshape& handshape,
                                   const SkinnedMesh* mesh, const GltfSettings& settings = {});
/// The hand animated through `sequence`: nodes at the first sample, one
/// animation with 16 rotation channels.
Result<GltfFile> gltfFromSequence(const HandModel& model, const HandshapeSequence& sequence,
                                  const SkinnedMesh* mesh, const GltfSettings& settings = {});

/// Checks the SkinnedMesh contract: matching sizes, triangle indices in
/// range, joints < 16, weights non-negative and finite with a positive sum,
/// no joint twice with non-zero weight, finite positions, non-zero normals.
/// Errors name the vertex or triangle.
Status validateSkinnedMesh(const SkinnedMesh& mesh);

}  // namespace handshape
