#pragma once
// Polygonisation of a sampled implicit function by marching tetrahedra
// (private to src/mesh). Each grid cube is split into the six tetrahedra of
// the Freudenthal (Kuhn) triangulation, which is conforming across cubes, so
// the zero set of the piecewise-linear interpolant is a closed 2-manifold as
// long as no sample is exactly zero and the grid's border is outside. Unlike
// marching cubes there are no ambiguous cases to resolve.

#include "handshape/core/math.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace handshape::mesh_detail {

/// A regular grid of samples: point (i, j, k) sits at origin + cell * (i, j, k).
struct SampleGrid {
  Vec3 origin = Vec3::Zero();
  double cell = 1.0;
  std::array<int, 3> points{0, 0, 0};  ///< samples along x, y, z
  /// Values, x fastest; negative inside. No value may be exactly 0.
  std::vector<float> values;
  /// Cubes (by their lowest corner) that may contain the surface; the others
  /// are skipped. Empty means all.
  std::vector<std::uint32_t> active_cubes;

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(points[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(points[1]) * static_cast<std::size_t>(k));
  }
  Vec3 position(int i, int j, int k) const { return origin + cell * Vec3(i, j, k); }
};

/// Samples `field` on a grid covering [lo, hi] (plus a border of one cell),
/// evaluating it exactly only near its zero set: blocks whose centre value
/// exceeds `lipschitz` times their half-diagonal are filled with that value.
SampleGrid sampleField(const std::function<double(const Vec3&)>& field, const Vec3& lo,
                       const Vec3& hi, double cell, double lipschitz);

struct TriangleSoup {
  std::vector<Vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise from outside
};

/// The zero set of the grid's piecewise-linear interpolant. Vertices are
/// shared between triangles (one per crossed grid edge).
TriangleSoup marchingTetrahedra(const SampleGrid& grid);

}  // namespace handshape::mesh_detail
