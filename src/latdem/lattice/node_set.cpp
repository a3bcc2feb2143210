#include "latdem/lattice/node_set.hpp"

#include <limits>

namespace latdem {

NodeSet edge_nodes(const HexLattice& lat, LatticeEdge edge) {
  NodeSet set;
  const int rows = lat.geometry.rows;
  if (lat.row_start.empty()) {
    // A lattice without rows (a random one): the nodes on the extreme lines.
    const double tol = 1e-9 * lat.geometry.spacing;
    double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
    for (std::size_t n = 0; n < lat.node_count(); ++n) {
      const Vec2 p = lat.position[n];
      if (n == 0 || p.x < lo_x) lo_x = p.x;
      if (n == 0 || p.x > hi_x) hi_x = p.x;
      if (n == 0 || p.y < lo_y) lo_y = p.y;
      if (n == 0 || p.y > hi_y) hi_y = p.y;
    }
    for (NodeId n = 0; n < lat.node_count(); ++n) {
      const Vec2 p = lat.position[n];
      const bool on = edge == LatticeEdge::left     ? p.x <= lo_x + tol
                      : edge == LatticeEdge::right  ? p.x >= hi_x - tol
                      : edge == LatticeEdge::bottom ? p.y <= lo_y + tol
                                                    : p.y >= hi_y - tol;
      if (on) set.push_back(n);
    }
    return set;
  }
  switch (edge) {
    // A row emptied by a hole has no edge node.
    case LatticeEdge::left:
      for (int r = 0; r < rows; ++r)
        if (lat.row_start[r + 1] > lat.row_start[r]) set.push_back(lat.row_start[r]);
      break;
    case LatticeEdge::right:
      for (int r = 0; r < rows; ++r)
        if (lat.row_start[r + 1] > lat.row_start[r]) set.push_back(lat.row_start[r + 1] - 1);
      break;
    case LatticeEdge::bottom:
      for (NodeId n = lat.row_start[0]; n < lat.row_start[1]; ++n) set.push_back(n);
      break;
    case LatticeEdge::top:
      for (NodeId n = lat.row_start[rows - 1]; n < lat.row_start[rows]; ++n) set.push_back(n);
      break;
  }
  return set;
}

NodeSet all_nodes(const HexLattice& lat) {
  NodeSet set(lat.node_count());
  for (NodeId n = 0; n < set.size(); ++n) set[n] = n;
  return set;
}

NodeSet nodes_in_box(const HexLattice& lat, Vec2 lo, Vec2 hi) {
  const double tol = 1e-9 * lat.geometry.spacing;
  NodeSet set;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    const Vec2 p = lat.position[n];
    if (p.x >= lo.x - tol && p.x <= hi.x + tol && p.y >= lo.y - tol && p.y <= hi.y + tol) set.push_back(n);
  }
  return set;
}

NodeSet nodes_in_circle(const HexLattice& lat, Vec2 centre, double radius) {
  const double tol = 1e-9 * lat.geometry.spacing;
  NodeSet set;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    if (norm(lat.position[n] - centre) <= radius + tol) set.push_back(n);
  }
  return set;
}

std::optional<NodeId> nearest_node(const HexLattice& lat, const NodeSet& candidates, Vec2 point) {
  std::optional<NodeId> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (NodeId n : candidates) {
    const Vec2 d = lat.position[n] - point;
    // A relative margin makes exact ties (a point midway between nodes) go to
    // the lowest id instead of to whichever round-off favours.
    const double d2 = dot(d, d);
    if (d2 < best_d2 * (1.0 - 1e-12)) {
      best_d2 = d2;
      best = n;
    }
  }
  return best;
}

}  // namespace latdem
