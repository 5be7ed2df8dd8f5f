#pragma once
// Hand meshes shared by the mesh, skinning and render tests, built once per
// test binary (a build takes about a second, several under the sanitizers).

#include "handshape/mesh/hand_mesh.h"

namespace handshape::testing {

inline const HandMesh& standardHandMesh(Side side = Side::Right) {
  static const HandMesh right = buildHandMesh(HandModel::standard()).value();
  static const HandMesh left = mirrored(right);
  return side == Side::Right ? right : left;
}

}  // namespace handshape::testing
