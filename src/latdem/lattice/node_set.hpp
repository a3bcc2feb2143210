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
/// inside it). bottom/top: the first/last row (of the whole lattice: a range
/// of its rows has them only where it holds them).
NodeSet edge_nodes(const HexRows& rows, LatticeEdge edge);
/// Of any lattice: the nodes on its extreme x and y lines, within 1e-9
/// `spacing` (the lattice's L, or its mean spacing).
NodeSet edge_nodes(const Triangulation& lattice, LatticeEdge edge, double spacing);
NodeSet all_nodes(const Triangulation& lattice);
/// Nodes with lo.x <= x <= hi.x and lo.y <= y <= hi.y (a tolerance of 1e-9
/// `spacing` keeps nodes that sit on the box's sides).
NodeSet nodes_in_box(const Triangulation& lattice, Vec2 lo, Vec2 hi, double spacing);
/// Nodes with |x - centre| <= radius (same tolerance).
NodeSet nodes_in_circle(const Triangulation& lattice, Vec2 centre, double radius, double spacing);

/// The nodes on the lattice's boundary: both ends of every spring that
/// borders one triangle only (outer edges, holes, notch flanks).
NodeSet boundary_nodes(const Triangulation& lattice);
/// Boundary nodes within `tolerance` of the segment from -> to ("the 10 mm
/// of the left edge between the notches", "a notch flank").
NodeSet boundary_nodes_on_segment(const Triangulation& lattice, Vec2 from, Vec2 to, double tolerance);
/// Boundary nodes within `tolerance` of the circle (centre, radius) whose
/// polar angle about the centre lies in [from_degrees, to_degrees],
/// counter-clockwise from +x (the range may wrap past 360: 350 to 10). "The
/// arc of the disc within 5 degrees of the top": 85 to 95.
NodeSet boundary_nodes_on_arc(const Triangulation& lattice, Vec2 centre, double radius, double from_degrees,
                              double to_degrees, double tolerance);

/// The node of `candidates` nearest to `point`; ties go to the lowest id.
std::optional<NodeId> nearest_node(const Triangulation& lattice, const NodeSet& candidates, Vec2 point);

}  // namespace latdem
