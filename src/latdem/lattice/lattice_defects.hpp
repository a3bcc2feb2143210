#pragma once
// Geometric defects of a lattice (the paper's "imitated defect", docs/model.md
// section 5): particles removed (a hole), springs that cross a segment (a
// slit, started broken), springs inside a region (a weak zone).
#include <vector>

#include "latdem/lattice/hex_plate.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem {

/// The lattice without the given nodes and every spring and triangle that
/// touches them; the remaining nodes keep their order (row by row) and get
/// consecutive ids. Rows emptied by the removal stay, with no nodes.
HexLattice without_nodes(const HexLattice& lattice, const NodeSet& removed);

/// Springs whose segment crosses the segment from a to b (touching an end
/// counts), in spring order.
std::vector<SpringId> springs_crossing(const Triangulation& lattice, Vec2 a, Vec2 b);
/// The same of the whole plate, by its ids, from the rows the segment spans
/// built a few at a time: what a rank holding one window finds of a slit.
std::vector<std::uint64_t> springs_crossing(const HexPlate& plate, Vec2 a, Vec2 b);

/// Springs whose midpoint is inside the box [lo, hi] or the circle (centre, radius).
std::vector<SpringId> springs_in_box(const Triangulation& lattice, Vec2 lo, Vec2 hi);
std::vector<SpringId> springs_in_circle(const Triangulation& lattice, Vec2 centre, double radius);

}  // namespace latdem
