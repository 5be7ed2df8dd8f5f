#pragma once
// Topology and geometry checks of a triangle mesh: is it closed, manifold and
// consistently wound, and what volume does it enclose. Used by the tests and
// available to exporters that want to check what they write.

#include "handshape/mesh/skinned_mesh.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace handshape {

/// Edge statistics of a triangle mesh. A closed, orientable 2-manifold has
/// no boundary, non-manifold or misoriented edges.
struct MeshTopology {
  std::size_t edges = 0;              ///< distinct undirected edges
  std::size_t boundary_edges = 0;     ///< used by exactly one triangle
  std::size_t nonmanifold_edges = 0;  ///< used by three or more triangles
  /// Edges used twice in the same direction: the two triangles disagree on
  /// the winding.
  std::size_t misoriented_edges = 0;
  std::size_t degenerate_triangles = 0;  ///< a repeated vertex index
  std::size_t unused_vertices = 0;       ///< referenced by no triangle
  /// Connected components of triangles (through shared edges).
  std::size_t components = 0;
  /// Euler characteristic V - E + F over the used vertices (2 per closed
  /// sphere-like component).
  long long euler_characteristic = 0;

  bool closedManifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_triangles == 0;
  }
};

/// Counts the edge statistics. Asserts that every index is < vertex_count.
MeshTopology meshTopology(std::size_t vertex_count,
                          std::span<const std::array<std::uint32_t, 3>> triangles);

/// Signed volume enclosed by a closed mesh (divergence theorem), mm³.
/// Positive when the triangles are counter-clockwise seen from outside.
double signedVolume(std::span<const Eigen::Vector3f> positions,
                    std::span<const std::array<std::uint32_t, 3>> triangles);

/// Why `mesh` breaks the SkinnedMesh contract (array sizes, joint indices,
/// weights non-negative and summing to 1 within `weight_tolerance`, unit
/// normals), or an empty string when it keeps it.
std::string skinnedMeshContractViolation(const SkinnedMesh& mesh, float weight_tolerance = 1e-5f);

}  // namespace handshape
