#include "latdem/lattice/triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace latdem {

Triangulation triangulation_from_triangles(std::vector<Vec2> position, std::vector<NodeId> triangles) {
  if (triangles.size() % 3 != 0) throw std::invalid_argument("triangles: the node list is not a multiple of 3");
  Triangulation t;
  t.position = std::move(position);
  t.triangle_nodes = std::move(triangles);
  const std::size_t n = t.position.size();
  const std::size_t count = t.triangle_count();
  // Every triangle's edges as (i < j, triangle), bucketed by i and sorted
  // within the bucket by (j, triangle): the edges are the distinct pairs in
  // (i, j) order, and each pair's triangles sit next to each other. Buckets
  // of 8 bytes an edge rather than one sort of all: the lattice's largest
  // temporary, about 50 B a node.
  std::vector<std::size_t> bucket(n + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    NodeId* v = &t.triangle_nodes[3 * k];
    for (int c = 0; c < 3; ++c) {
      if (v[c] >= n)
        throw std::invalid_argument("triangle " + std::to_string(k) + " names node " + std::to_string(v[c]) +
                                    ", beyond the " + std::to_string(n) + " nodes");
    }
    const double twice_area = cross(t.position[v[1]] - t.position[v[0]], t.position[v[2]] - t.position[v[0]]);
    if (!(twice_area != 0.0)) throw std::invalid_argument("triangle " + std::to_string(k) + " has zero area");
    if (twice_area < 0.0) std::swap(v[1], v[2]);
    for (int e = 0; e < 3; ++e) ++bucket[std::min(v[e], v[(e + 1) % 3]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) bucket[i + 1] += bucket[i];
  std::vector<std::uint64_t> corners(3 * count);  // (j << 32) | triangle
  {
    std::vector<std::size_t> next(bucket.begin(), bucket.end() - 1);
    for (std::size_t k = 0; k < count; ++k) {
      const NodeId* v = &t.triangle_nodes[3 * k];
      for (int e = 0; e < 3; ++e) {
        const NodeId a = v[e], b = v[(e + 1) % 3];
        corners[next[std::min(a, b)]++] = (std::uint64_t{std::max(a, b)} << 32) | k;
      }
    }
  }
  // A planar triangulation has at most 3 F / 2 + N / 2 edges (the boundary's fewer than N).
  const std::size_t most = 3 * count / 2 + n / 2 + 1;
  t.spring_i.reserve(most);
  t.spring_j.reserve(most);
  t.spring_triangles.reserve(most);
  t.triangle_springs.assign(3 * count, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(corners.begin() + static_cast<std::ptrdiff_t>(bucket[i]),
              corners.begin() + static_cast<std::ptrdiff_t>(bucket[i + 1]));
    for (std::size_t c = bucket[i]; c < bucket[i + 1];) {
      const auto j = static_cast<NodeId>(corners[c] >> 32);
      std::size_t d = c;
      while (d < bucket[i + 1] && static_cast<NodeId>(corners[d] >> 32) == j) ++d;
      if (d - c > 2) {
        throw std::invalid_argument("the edge between nodes " + std::to_string(i) + " and " + std::to_string(j) +
                                    " borders " + std::to_string(d - c) + " triangles: triangles overlap");
      }
      const auto id = static_cast<SpringId>(t.spring_i.size());
      t.spring_i.push_back(static_cast<NodeId>(i));
      t.spring_j.push_back(j);
      t.spring_triangles.push_back(static_cast<std::uint8_t>(d - c));
      for (std::size_t k = c; k < d; ++k) {
        const std::size_t triangle = corners[k] & 0xffffffffu;
        const NodeId* v = &t.triangle_nodes[3 * triangle];
        for (std::size_t e = 0; e < 3; ++e) {
          const NodeId a = v[e], b = v[(e + 1) % 3];
          if (std::min(a, b) == i && std::max(a, b) == j) t.triangle_springs[3 * triangle + e] = id;
        }
      }
      c = d;
    }
  }
  return t;
}

std::vector<NodeId> isolated_nodes(const Triangulation& t) {
  std::vector<std::uint8_t> used(t.node_count(), 0);
  for (NodeId v : t.triangle_nodes) used[v] = 1;
  std::vector<NodeId> out;
  for (std::size_t k = 0; k < used.size(); ++k)
    if (used[k] == 0) out.push_back(static_cast<NodeId>(k));
  return out;
}

Triangulation renumbered_by_band(const Triangulation& t, double band_width) {
  std::vector<NodeId> new_id;
  return renumbered_by_band(t, band_width, new_id);
}

Triangulation renumbered_by_band(const Triangulation& t, double band_width, std::vector<NodeId>& new_id) {
  if (!(std::isfinite(band_width) && band_width > 0.0))
    throw std::invalid_argument("renumbering by band: the band width " + std::to_string(band_width) +
                                " m is not finite and positive");
  const std::size_t n = t.node_count();
  struct Keyed {
    double band;
    Vec2 p;
    NodeId old;
  };
  std::vector<Keyed> keyed(n);
  for (std::size_t k = 0; k < n; ++k)
    keyed[k] = {std::floor(t.position[k].y / band_width), t.position[k], static_cast<NodeId>(k)};
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.band != b.band ? a.band < b.band
           : a.p.x != b.p.x ? a.p.x < b.p.x
           : a.p.y != b.p.y ? a.p.y < b.p.y
                            : a.old < b.old;
  });
  new_id.assign(n, 0);
  std::vector<Vec2> position(n);
  for (std::size_t k = 0; k < n; ++k) {
    new_id[keyed[k].old] = static_cast<NodeId>(k);
    position[k] = keyed[k].p;
  }
  // Triangles mapped through, each rotated to start at its lowest node (a
  // rotation keeps it counter-clockwise), sorted: the canonical order the band
  // schedule reads (triangles sorted by their lowest node).
  struct Triangle {
    NodeId v[3];
  };
  std::vector<Triangle> triangles(t.triangle_count());
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    Triangle& tri = triangles[k];
    for (int c = 0; c < 3; ++c) tri.v[c] = new_id[t.triangle_nodes[3 * k + static_cast<std::size_t>(c)]];
    std::rotate(tri.v, std::min_element(tri.v, tri.v + 3), tri.v + 3);
  }
  std::sort(triangles.begin(), triangles.end(), [](const Triangle& a, const Triangle& b) {
    return std::lexicographical_compare(a.v, a.v + 3, b.v, b.v + 3);
  });
  std::vector<NodeId> nodes;
  nodes.reserve(3 * triangles.size());
  for (const Triangle& tri : triangles) nodes.insert(nodes.end(), tri.v, tri.v + 3);
  return triangulation_from_triangles(std::move(position), std::move(nodes));
}

}  // namespace latdem
