#include "latdem/lattice/node_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace latdem {

NodeSet edge_nodes(const Triangulation& lat, LatticeEdge edge, double spacing) {
  NodeSet set;
  const double tol = 1e-9 * spacing;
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

NodeSet edge_nodes(const HexRows& hex, LatticeEdge edge) {
  NodeSet set;
  const int rows = hex.geometry.rows;
  // A range of the rows (build_hex_lattice_rows) has the bottom or top
  // edge only where it holds the whole lattice's first or last row.
  const int held = static_cast<int>(hex.row_start.size()) - 1;
  switch (edge) {
    // A row emptied by a hole has no edge node.
    case LatticeEdge::left:
      for (int r = 0; r < held; ++r)
        if (hex.row_start[r + 1] > hex.row_start[r]) set.push_back(hex.row_start[r]);
      break;
    case LatticeEdge::right:
      for (int r = 0; r < held; ++r)
        if (hex.row_start[r + 1] > hex.row_start[r]) set.push_back(hex.row_start[r + 1] - 1);
      break;
    case LatticeEdge::bottom:
      if (hex.first_row == 0)
        for (NodeId n = hex.row_start[0]; n < hex.row_start[1]; ++n) set.push_back(n);
      break;
    case LatticeEdge::top:
      if (hex.first_row + held == rows)
        for (NodeId n = hex.row_start[held - 1]; n < hex.row_start[held]; ++n) set.push_back(n);
      break;
  }
  return set;
}

NodeSet all_nodes(const Triangulation& lat) {
  NodeSet set(lat.node_count());
  for (NodeId n = 0; n < set.size(); ++n) set[n] = n;
  return set;
}

NodeSet nodes_in_box(const Triangulation& lat, Vec2 lo, Vec2 hi, double spacing) {
  const double tol = 1e-9 * spacing;
  NodeSet set;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    const Vec2 p = lat.position[n];
    if (p.x >= lo.x - tol && p.x <= hi.x + tol && p.y >= lo.y - tol && p.y <= hi.y + tol) set.push_back(n);
  }
  return set;
}

NodeSet nodes_in_circle(const Triangulation& lat, Vec2 centre, double radius, double spacing) {
  const double tol = 1e-9 * spacing;
  NodeSet set;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    if (norm(lat.position[n] - centre) <= radius + tol) set.push_back(n);
  }
  return set;
}

NodeSet boundary_nodes(const Triangulation& lat) {
  std::vector<std::uint8_t> on(lat.node_count(), 0);
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    if (lat.spring_triangles[e] == 1) on[lat.spring_i[e]] = on[lat.spring_j[e]] = 1;
  }
  NodeSet set;
  for (NodeId n = 0; n < lat.node_count(); ++n)
    if (on[n] != 0) set.push_back(n);
  return set;
}

NodeSet boundary_nodes_on_segment(const Triangulation& lat, Vec2 from, Vec2 to, double tolerance) {
  const Vec2 d = to - from;
  const double length2 = dot(d, d);
  NodeSet set;
  for (NodeId n : boundary_nodes(lat)) {
    const Vec2 p = lat.position[n] - from;
    const double s = length2 > 0.0 ? std::clamp(dot(p, d) / length2, 0.0, 1.0) : 0.0;
    if (norm(p - s * d) <= tolerance) set.push_back(n);
  }
  return set;
}

NodeSet boundary_nodes_on_arc(const Triangulation& lat, Vec2 centre, double radius, double from_degrees,
                              double to_degrees, double tolerance) {
  // Angles in [0, 360) and the range as a start and a counter-clockwise sweep.
  const auto wrap = [](double a) { return a - 360.0 * std::floor(a / 360.0); };
  const double start = wrap(from_degrees);
  const double sweep = to_degrees - from_degrees >= 360.0 ? 360.0 : wrap(to_degrees - from_degrees);
  const double slack = 1e-9;  // degrees: a node exactly on a limit stays in on every machine's atan2
  NodeSet set;
  for (NodeId n : boundary_nodes(lat)) {
    const Vec2 p = lat.position[n] - centre;
    if (std::abs(norm(p) - radius) > tolerance) continue;
    const double angle = wrap(std::atan2(p.y, p.x) * (180.0 / 3.14159265358979323846));
    const double past = wrap(angle - start);
    if (past <= sweep + slack || past >= 360.0 - slack) set.push_back(n);
  }
  return set;
}

std::optional<NodeId> nearest_node(const Triangulation& lat, const NodeSet& candidates, Vec2 point) {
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
