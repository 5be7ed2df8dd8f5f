// Mesh topology and volume checks (see mesh_checks.h).

#include "handshape/mesh/mesh_checks.h"

#include "handshape/core/assert.h"
#include "handshape/model/digits.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace handshape {
namespace {

struct EdgeUse {
  int count = 0;
  int forward = 0;  // uses as (low -> high)
  std::uint32_t first_triangle = 0;
};

std::size_t findRoot(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

MeshTopology meshTopology(std::size_t vertex_count,
                          std::span<const std::array<std::uint32_t, 3>> triangles) {
  MeshTopology t;
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(3 * triangles.size() / 2 + 1);
  std::vector<char> used(vertex_count, 0);
  std::vector<std::size_t> parent(triangles.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& tri = triangles[f];
    for (std::uint32_t v : tri) {
      HANDSHAPE_ASSERT(v < vertex_count, "triangle index out of range");
      used[v] = 1;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++t.degenerate_triangles;
      continue;
    }
    for (std::size_t e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      EdgeUse& use = edges[key];
      if (use.count == 0)
        use.first_triangle = static_cast<std::uint32_t>(f);
      else
        parent[findRoot(parent, f)] = findRoot(parent, use.first_triangle);
      ++use.count;
      if (a < b) ++use.forward;
    }
  }
  t.edges = edges.size();
  for (const auto& [key, use] : edges) {
    if (use.count == 1) ++t.boundary_edges;
    if (use.count > 2) ++t.nonmanifold_edges;
    if (use.count == 2 && use.forward != 1) ++t.misoriented_edges;
  }
  std::size_t used_count = 0;
  for (char u : used) used_count += u != 0 ? 1 : 0;
  t.unused_vertices = vertex_count - used_count;
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (findRoot(parent, f) == f) ++t.components;
  t.euler_characteristic = static_cast<long long>(used_count) - static_cast<long long>(t.edges) +
                           static_cast<long long>(triangles.size());
  return t;
}

double signedVolume(std::span<const Eigen::Vector3f> positions,
                    std::span<const std::array<std::uint32_t, 3>> triangles) {
  double v = 0;
  for (const auto& tri : triangles) {
    const Eigen::Vector3d a = positions[tri[0]].cast<double>();
    const Eigen::Vector3d b = positions[tri[1]].cast<double>();
    const Eigen::Vector3d c = positions[tri[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

std::string skinnedMeshContractViolation(const SkinnedMesh& mesh, float weight_tolerance) {
  const std::size_t n = mesh.vertexCount();
  if (mesh.normals.size() != n || mesh.joints.size() != n || mesh.weights.size() != n)
    return "normals, joints and weights must have one entry per position";
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t)
      if (v >= n) return "triangle index " + std::to_string(v) + " >= vertex count";
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.positions[i].allFinite())
      return "vertex " + std::to_string(i) + ": position not finite";
    if (std::abs(mesh.normals[i].norm() - 1.0f) > 1e-3f)
      return "vertex " + std::to_string(i) + ": normal not unit length";
    float sum = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      if (mesh.joints[i][k] >= kBodyCount) return "vertex " + std::to_string(i) + ": joint >= 16";
      if (!(mesh.weights[i][k] >= 0)) return "vertex " + std::to_string(i) + ": negative weight";
      if (mesh.weights[i][k] == 0 && mesh.joints[i][k] != 0)
        return "vertex " + std::to_string(i) + ": unused slot must be joint 0";
      for (std::size_t j = 0; j < k; ++j)
        if (mesh.weights[i][k] > 0 && mesh.weights[i][j] > 0 &&
            mesh.joints[i][j] == mesh.joints[i][k])
          return "vertex " + std::to_string(i) + ": joint used twice";
      sum += mesh.weights[i][k];
    }
    if (std::abs(sum - 1.0f) > weight_tolerance)
      return "vertex " + std::to_string(i) + ": weights sum to " + std::to_string(sum);
  }
  return {};
}

}  // namespace handshape
