#pragma once
// A small stand-in skinned mesh: one box per bone. It exists so that the
// exporters and their real-client tests have a SkinnedMesh to work with that
// is simple enough to check by hand; the procedural hand surface is the mesh
// for people to look at.

#include "handshape/mesh/skinned_mesh.h"
#include "handshape/model/hand_model.h"

namespace handshape {

/// One box per digit bone (from its joint to the next joint or the tip; width
/// = the finger's joint width, P_i for the proximal and D_i beyond; thickness
/// 0.8 × width; the thumb 0.9 × the index width) and one palm slab (wrist to
/// the knuckle line, index to pinky MCP, 0.25 HB thick), in the bind pose
/// (the neutral handshape, right hand, palm frame, mm). The vertices of a
/// bone's proximal face are weighted 50/50 with the parent body, so the skin
/// bends at the joints; every other vertex follows its own body only. Flat
/// shaded: each face has its own four vertices, so 24 vertices and 12
/// triangles per box, 384 vertices in all.
SkinnedMesh boneBoxMesh(const HandModel& model);

}  // namespace handshape
