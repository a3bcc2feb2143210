#pragma once
// Named groups of lattice nodes: the plate's four edges and any box or circle
// region. Walls, loads and probes refer to node sets by name.
#include <optional>
#include <string>
#include <vector>

#include "latdem/lattice/hex_lattice.hpp"

namespace latdem {

/// Sorted, unique node ids.
using NodeSet = std::vector<NodeId>;

enum class LatticeEdge { left, right, bottom, top };

/// left/right: the first/last node of every row (the particles whose hexagons
/// touch x = 0 or x = nx L: even rows end on the line, odd rows half a spacing
/// inside it). bottom/top: the first/last row. A lattice without rows (a
/// random one, row_start empty): the nodes on its extreme x and y lines.
NodeSet edge_nodes(const HexLattice& lattice, LatticeEdge edge);
NodeSet all_nodes(const HexLattice& lattice);
/// Nodes with lo.x <= x <= hi.x and lo.y <= y <= hi.y (a tolerance of 1e-9 L
/// keeps nodes that sit on the box's sides).
NodeSet nodes_in_box(const HexLattice& lattice, Vec2 lo, Vec2 hi);
/// Nodes with |x - centre| <= radius (same tolerance).
NodeSet nodes_in_circle(const HexLattice& lattice, Vec2 centre, double radius);

/// The node of `candidates` nearest to `point`; ties go to the lowest id.
std::optional<NodeId> nearest_node(const HexLattice& lattice, const NodeSet& candidates, Vec2 point);

}  // namespace latdem
