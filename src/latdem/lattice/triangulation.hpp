#pragma once
// A lattice as the engine sees it when it is not the regular hexagonal one:
// nodes and the triangles between them, with the edges (the springs) and
// which triangles border each edge derived from the triangles. Any 2D
// specimen on any lattice (random, meshed, clipped) reaches the engine as one.
#include <cstdint>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"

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

/// The regular lattice as a triangulation: the same nodes and triangles, its
/// edges in the triangulation's (i, j) order.
Triangulation triangulation_of(const HexLattice& lattice);

/// Nodes that belong to no triangle (they would have no spring and no mass).
std::vector<NodeId> isolated_nodes(const Triangulation& t);

}  // namespace latdem
