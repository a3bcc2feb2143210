#include "latdem/lattice/lattice_defects.hpp"

#include <algorithm>

namespace latdem {
namespace {

constexpr NodeId kRemoved = 0xffffffffu;

bool segments_cross(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  // Orientation tests; collinear overlaps count as crossing.
  const auto side = [](Vec2 o, Vec2 x, Vec2 y) { return cross(x - o, y - o); };
  const double d1 = side(a, b, p), d2 = side(a, b, q), d3 = side(p, q, a), d4 = side(p, q, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto on_segment = [](Vec2 o, Vec2 x, Vec2 y) {
    return std::min(o.x, x.x) <= y.x && y.x <= std::max(o.x, x.x) && std::min(o.y, x.y) <= y.y &&
           y.y <= std::max(o.y, x.y);
  };
  return (d1 == 0 && on_segment(a, b, p)) || (d2 == 0 && on_segment(a, b, q)) || (d3 == 0 && on_segment(p, q, a)) ||
         (d4 == 0 && on_segment(p, q, b));
}

Vec2 midpoint(const Triangulation& lat, SpringId e) {
  return 0.5 * (lat.position[lat.spring_i[e]] + lat.position[lat.spring_j[e]]);
}

}  // namespace

HexLattice without_nodes(const HexLattice& lat, const NodeSet& removed) {
  std::vector<NodeId> new_id(lat.node_count(), 0);
  for (NodeId n : removed) new_id[n] = kRemoved;
  HexLattice out;
  out.geometry = lat.geometry;
  out.first_row = lat.first_row;
  NodeId next = 0;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    if (new_id[n] == kRemoved) continue;
    new_id[n] = next++;
    out.position.push_back(lat.position[n]);
    out.row_of.push_back(lat.row_of[n]);
  }
  // The rows it holds (all of them, or a range: build_hex_lattice_rows), each where its first kept node is.
  out.row_start.assign(lat.row_start.size(), 0);
  for (std::size_t k = 0; k < out.row_start.size(); ++k) {
    const int r = lat.first_row + static_cast<int>(k);
    out.row_start[k] =
        static_cast<NodeId>(std::lower_bound(out.row_of.begin(), out.row_of.end(), r) - out.row_of.begin());
  }
  // Each kept spring's new id (4 bytes a spring: a lattice of 1e7 particles
  // would otherwise need a hash map of its 3e7 springs beside its copy).
  std::vector<SpringId> new_spring(lat.spring_count(), kRemoved);
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    const NodeId i = new_id[lat.spring_i[e]], j = new_id[lat.spring_j[e]];
    if (i == kRemoved || j == kRemoved) continue;
    new_spring[e] = static_cast<SpringId>(out.spring_i.size());
    out.spring_i.push_back(i);
    out.spring_j.push_back(j);
  }
  out.spring_triangles.assign(out.spring_i.size(), 0);
  for (std::size_t t = 0; t < lat.triangle_count(); ++t) {
    const NodeId a = new_id[lat.triangle_nodes[3 * t]], b = new_id[lat.triangle_nodes[3 * t + 1]],
                 c = new_id[lat.triangle_nodes[3 * t + 2]];
    if (a == kRemoved || b == kRemoved || c == kRemoved) continue;
    out.triangle_nodes.insert(out.triangle_nodes.end(), {a, b, c});
    // Its edges (a, b), (b, c), (c, a) are the old triangle's, in that order.
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId e = new_spring[lat.triangle_springs[3 * t + k]];
      out.triangle_springs.push_back(e);
      ++out.spring_triangles[e];
    }
  }
  return out;
}

std::vector<SpringId> springs_crossing(const Triangulation& lat, Vec2 a, Vec2 b) {
  std::vector<SpringId> out;
  for (SpringId e = 0; e < lat.spring_count(); ++e)
    if (segments_cross(lat.position[lat.spring_i[e]], lat.position[lat.spring_j[e]], a, b)) out.push_back(e);
  return out;
}

std::vector<std::uint64_t> springs_crossing(const HexPlate& plate, Vec2 a, Vec2 b) {
  const LatticeGeometry& g = plate.geometry();
  // A spring across the segment has its end i at most a row below the
  // segment's lowest point (the row to spare) and no higher than its highest.
  const auto [first, last] = hex_rows_reached(g, std::min(a.y, b.y), std::max(a.y, b.y));
  const int end = last + 1;
  constexpr int kRowsAtATime = 64;
  std::vector<std::uint64_t> out;
  for (int r0 = first; r0 < end; r0 += kRowsAtATime) {
    // Rows [r0, r1) and the row above, whose up-links numbered as the whole's.
    const int r1 = std::min(end, r0 + kRowsAtATime);
    const HexLattice rows = plate.rows(r0, std::min(g.rows, r1 + 1));
    const std::uint64_t owned = plate.row_spring_begin(r1) - plate.row_spring_begin(r0);
    for (const SpringId e : springs_crossing(rows, a, b))
      if (e < owned) out.push_back(plate.row_spring_begin(r0) + e);
  }
  return out;
}

std::vector<SpringId> springs_in_box(const Triangulation& lat, Vec2 lo, Vec2 hi) {
  std::vector<SpringId> out;
  for (SpringId e = 0; e < lat.spring_count(); ++e) {
    const Vec2 m = midpoint(lat, e);
    if (m.x >= lo.x && m.x <= hi.x && m.y >= lo.y && m.y <= hi.y) out.push_back(e);
  }
  return out;
}

std::vector<SpringId> springs_in_circle(const Triangulation& lat, Vec2 centre, double radius) {
  std::vector<SpringId> out;
  for (SpringId e = 0; e < lat.spring_count(); ++e)
    if (norm(midpoint(lat, e) - centre) <= radius) out.push_back(e);
  return out;
}

}  // namespace latdem
