#pragma once
// Edge-collapse decimation that keeps a closed manifold closed and manifold
// (private to src/mesh). Marching tetrahedra leaves many short edges and
// slivers; collapsing every edge shorter than a target length, shortest
// first, evens the triangles out. A collapse is refused when it would break
// the link condition (Dey et al. 1999; the two end points may share only the
// two vertices opposite the edge), fold a triangle over, or make an edge
// longer than the maximum, so the topology and orientation never change.

#include "handshape/core/math.h"

#include <array>
#include <cstdint>
#include <vector>

namespace handshape::mesh_detail {

struct DecimateSettings {
  double target_edge = 1.6;  ///< mm: edges shorter than this are collapsed
  double max_edge = 3.0;     ///< mm: no collapse may create a longer edge
  /// Minimum cosine between a triangle's normal before and after a collapse.
  double min_normal_cos = 0.6;
};

/// Decimates in place and compacts: unused vertices are removed and the
/// triangles renumbered.
void decimate(std::vector<Vec3>& positions, std::vector<std::array<std::uint32_t, 3>>& triangles,
              const DecimateSettings& settings);

}  // namespace handshape::mesh_detail
