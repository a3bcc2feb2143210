#include "latdem/lattice/triangulation.hpp"

#include <algorithm>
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
  // Every triangle's edges as (i < j, triangle, corner), sorted: the edges are
  // the distinct pairs, and each pair's triangles sit next to each other.
  struct Corner {
    NodeId i, j;
    std::uint32_t triangle;
    std::uint8_t edge;
  };
  std::vector<Corner> corners;
  corners.reserve(3 * count);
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
    for (std::uint8_t e = 0; e < 3; ++e) {
      const NodeId a = v[e], b = v[(e + 1) % 3];
      corners.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(k), e});
    }
  }
  std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) {
    return x.i != y.i ? x.i < y.i : x.j != y.j ? x.j < y.j : x.triangle < y.triangle;
  });
  t.triangle_springs.assign(3 * count, 0);
  for (std::size_t c = 0; c < corners.size();) {
    std::size_t d = c;
    while (d < corners.size() && corners[d].i == corners[c].i && corners[d].j == corners[c].j) ++d;
    if (d - c > 2) {
      throw std::invalid_argument("the edge between nodes " + std::to_string(corners[c].i) + " and " +
                                  std::to_string(corners[c].j) + " borders " + std::to_string(d - c) +
                                  " triangles: triangles overlap");
    }
    const auto id = static_cast<SpringId>(t.spring_i.size());
    t.spring_i.push_back(corners[c].i);
    t.spring_j.push_back(corners[c].j);
    t.spring_triangles.push_back(static_cast<std::uint8_t>(d - c));
    for (std::size_t k = c; k < d; ++k) t.triangle_springs[3 * corners[k].triangle + corners[k].edge] = id;
    c = d;
  }
  return t;
}

Triangulation triangulation_of(const HexLattice& lattice) {
  return triangulation_from_triangles(lattice.position, lattice.triangle_nodes);
}

std::vector<NodeId> isolated_nodes(const Triangulation& t) {
  std::vector<std::uint8_t> used(t.node_count(), 0);
  for (NodeId v : t.triangle_nodes) used[v] = 1;
  std::vector<NodeId> out;
  for (std::size_t k = 0; k < used.size(); ++k)
    if (used[k] == 0) out.push_back(static_cast<NodeId>(k));
  return out;
}

}  // namespace latdem
