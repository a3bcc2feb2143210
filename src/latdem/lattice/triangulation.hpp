#pragma once
// A lattice as the engine sees it: nodes and the triangles between them,
// with the edges (the springs) and which triangles border each edge derived
// from the triangles. Any 2D specimen on any lattice (random, meshed,
// clipped, and the regular one: a HexLattice is one with its rows,
// hex_lattice.hpp) reaches the engine as one.
#include <cstdint>
#include <vector>

#include "latdem/core/ids.hpp"
#include "latdem/core/vec2.hpp"

namespace latdem {

struct Triangulation {
  std::vector<Vec2> position;                  ///< reference node positions X, m
  std::vector<NodeId> triangle_nodes;          ///< 3 per triangle, counter-clockwise
  std::vector<NodeId> spring_i;                ///< edge end i (i < j), edges sorted by (i, j)
  std::vector<NodeId> spring_j;                ///< edge end j
  std::vector<std::uint8_t> spring_triangles;  ///< triangles bordering the edge: 1 on the boundary, 2 inside
  std::vector<SpringId> triangle_springs;      ///< each triangle's edges (n0,n1), (n1,n2), (n2,n0)

  [[nodiscard]] std::size_t node_count() const { return position.size(); }
  [[nodiscard]] std::size_t spring_count() const { return spring_i.size(); }
  [[nodiscard]] std::size_t triangle_count() const { return triangle_nodes.size() / 3; }
};

/// The triangulation of `triangles` (3 node ids each, any orientation) over
/// `position`: triangles turned counter-clockwise, edges derived. Throws
/// std::invalid_argument for a node id out of range, a triangle of zero
/// area, or an edge shared by more than two triangles.
Triangulation triangulation_from_triangles(std::vector<Vec2> position, std::vector<NodeId> triangles);

/// Nodes that belong to no triangle (they would have no spring and no mass).
std::vector<NodeId> isolated_nodes(const Triangulation& t);

/// The same triangulation with its nodes renumbered by the row band
/// floor(y / band_width), then by x, then by y (then by the old id, for nodes
/// at one position), the order random_lattice.cpp's sort_by_band gives, so
/// that band_schedule_by_connectivity cuts it into slabs of y. Each triangle,
/// mapped through, starts at its lowest node (still counter-clockwise), the
/// triangles sorted by their nodes, and the edges rebuilt by
/// triangulation_from_triangles. Positions are permuted, bitwise unchanged. Throws
/// std::invalid_argument for a band_width that is not finite and positive.
Triangulation renumbered_by_band(const Triangulation& t, double band_width);

/// The same, also giving the permutation: new_id[old] is the old node's id in
/// the result (new_id has node_count() entries), so node sets can follow.
Triangulation renumbered_by_band(const Triangulation& t, double band_width, std::vector<NodeId>& new_id);

}  // namespace latdem
