// Edge-collapse decimation (see decimate.h).

#include "decimate.h"

#include "handshape/core/assert.h"

#include <algorithm>
#include <queue>

namespace handshape::mesh_detail {
namespace {

struct Candidate {
  double length;
  std::uint32_t a, b;
  bool operator>(const Candidate& o) const { return length > o.length; }
};

class Collapser {
 public:
  Collapser(std::vector<Vec3>& positions, std::vector<std::array<std::uint32_t, 3>>& triangles,
            const DecimateSettings& settings)
      : p_(positions),
        t_(triangles),
        s_(settings),
        around_(positions.size()),
        alive_(triangles.size(), 1) {
    for (std::uint32_t f = 0; f < t_.size(); ++f)
      for (std::uint32_t v : t_[f]) around_[v].push_back(f);
  }

  void run() {
    std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
    for (const auto& tri : t_)
      for (std::size_t e = 0; e < 3; ++e) {
        const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
        if (a < b) push(queue, a, b);
      }
    while (!queue.empty()) {
      const Candidate c = queue.top();
      queue.pop();
      if (around_[c.a].empty() || around_[c.b].empty()) continue;  // a vertex is gone
      const double length = (p_[c.a] - p_[c.b]).norm();
      if (length != c.length) continue;  // stale: the edge was re-queued when it changed
      if (!collapse(c.a, c.b)) continue;
      for (std::uint32_t n : neighbours(c.a)) push(queue, std::min(c.a, n), std::max(c.a, n));
    }
  }

  void compact() {
    std::vector<std::uint32_t> remap(p_.size(), ~0u);
    std::vector<Vec3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::size_t f = 0; f < t_.size(); ++f) {
      if (!alive_[f]) continue;
      std::array<std::uint32_t, 3> tri = t_[f];
      for (std::uint32_t& v : tri) {
        if (remap[v] == ~0u) {
          remap[v] = static_cast<std::uint32_t>(positions.size());
          positions.push_back(p_[v]);
        }
        v = remap[v];
      }
      triangles.push_back(tri);
    }
    p_ = std::move(positions);
    t_ = std::move(triangles);
  }

 private:
  void push(std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>>& q,
            std::uint32_t a, std::uint32_t b) {
    const double length = (p_[a] - p_[b]).norm();
    if (length < s_.target_edge) q.push({length, a, b});
  }

  std::vector<std::uint32_t> neighbours(std::uint32_t v) const {
    std::vector<std::uint32_t> n;
    for (std::uint32_t f : around_[v])
      for (std::uint32_t w : t_[f])
        if (w != v) n.push_back(w);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }

  Vec3 normal(const std::array<std::uint32_t, 3>& tri, std::uint32_t moved, const Vec3& to) const {
    auto at = [&](std::uint32_t v) { return v == moved ? to : p_[v]; };
    return (at(tri[1]) - at(tri[0])).cross(at(tri[2]) - at(tri[0]));
  }

  // Collapses b into a, moving a to the edge's midpoint.
  bool collapse(std::uint32_t a, std::uint32_t b) {
    // The triangles on the edge, and the link condition.
    std::vector<std::uint32_t> shared;
    for (std::uint32_t f : around_[a])
      if (std::find(t_[f].begin(), t_[f].end(), b) != t_[f].end()) shared.push_back(f);
    if (shared.size() != 2) return false;  // not an interior edge of a manifold
    const std::vector<std::uint32_t> na = neighbours(a), nb = neighbours(b);
    std::vector<std::uint32_t> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) return false;
    if (na.size() <= 3 || nb.size() <= 3) return false;  // would leave a valence-2 vertex

    const Vec3 to = 0.5 * (p_[a] + p_[b]);
    // No fold-over, no degenerate triangle, no edge beyond the maximum.
    for (std::uint32_t v : {a, b}) {
      for (std::uint32_t f : around_[v]) {
        if (f == shared[0] || f == shared[1]) continue;
        const Vec3 before = normal(t_[f], v, p_[v]);
        const Vec3 after = normal(t_[f], v, to);
        const double nb2 = before.norm(), na2 = after.norm();
        if (na2 < 1e-12) return false;
        if (nb2 > 1e-12 && before.dot(after) < s_.min_normal_cos * nb2 * na2) return false;
        for (std::uint32_t w : t_[f])
          if (w != v && (p_[w] - to).norm() > s_.max_edge) return false;
      }
    }
    for (std::uint32_t f : shared) {
      alive_[f] = 0;
      for (std::uint32_t w : t_[f])
        if (w != a && w != b) erase(around_[w], f);
    }
    std::vector<std::uint32_t> merged;
    for (std::uint32_t v : {a, b})
      for (std::uint32_t f : around_[v])
        if (alive_[f]) merged.push_back(f);
    for (std::uint32_t f : around_[b])
      if (alive_[f])
        for (std::uint32_t& w : t_[f])
          if (w == b) w = a;
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    around_[a] = std::move(merged);
    around_[b].clear();
    p_[a] = to;
    return true;
  }

  static void erase(std::vector<std::uint32_t>& v, std::uint32_t x) {
    v.erase(std::remove(v.begin(), v.end(), x), v.end());
  }

  std::vector<Vec3>& p_;
  std::vector<std::array<std::uint32_t, 3>>& t_;
  DecimateSettings s_;
  std::vector<std::vector<std::uint32_t>> around_;
  std::vector<char> alive_;
};

}  // namespace

void decimate(std::vector<Vec3>& positions, std::vector<std::array<std::uint32_t, 3>>& triangles,
              const DecimateSettings& settings) {
  HANDSHAPE_ASSERT(settings.target_edge > 0 && settings.max_edge >= settings.target_edge,
                   "decimation lengths must be positive and ordered");
  Collapser c(positions, triangles, settings);
  c.run();
  c.compact();
}

}  // namespace handshape::mesh_detail
