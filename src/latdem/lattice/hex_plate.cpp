#include "latdem/lattice/hex_plate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "latdem/lattice/lattice_defects.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem {
namespace {

std::uint64_t nodes_in_row(const LatticeGeometry& g, int row) {
  const auto nx = static_cast<std::uint64_t>(g.subdivisions);
  return row % 2 == 0 ? nx + 1 : nx;
}

/// The rows [lo, hi] hole `hole` may remove a particle of, a row to spare
/// on each side (and so also the row below its lowest: that row's
/// up-links and triangles go with it); lo > hi where it reaches none.
std::pair<int, int> rows_reached(const LatticeGeometry& g, const CircularHole& hole) {
  // nodes_in_circle's test, |x - centre| <= radius + 1e-9 L: no particle
  // farther than `reach` in y is removed.
  const double reach = hole.radius + 1e-9 * g.spacing;
  if (std::isnan(reach) || std::isnan(hole.centre.y) || reach < 0.0) return {1, 0};
  return hex_rows_reached(g, hole.centre.y - reach, hole.centre.y + reach);
}

/// The last row of [0, rows) whose `begin(row)` (ascending in the row) is at
/// most `id`: the row holding `id`, also where rows holding nothing (emptied
/// by a hole) share a begin with the row after them.
template <class Begin>
int last_row_at_or_below(int rows, std::uint64_t id, Begin begin) {
  int lo = 0, hi = rows - 1;
  while (lo < hi) {
    const int mid = lo + (hi - lo + 1) / 2;
    if (begin(mid) <= id) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

}  // namespace

HexPlate::HexPlate(const LatticeGeometry& geometry, std::vector<CircularHole> holes)
    : geometry_(geometry), holes_(std::move(holes)), removed_by_hole_(holes_.size(), 0) {
  const LatticeGeometry& g = geometry_;
  if (g.subdivisions < 2 || g.rows < 2) {
    throw std::invalid_argument("hex lattice needs at least 2 subdivisions and 2 rows");
  }
  // The rows any hole reaches, as ascending disjoint intervals.
  std::vector<std::pair<int, int>> reached;
  for (const CircularHole& hole : holes_) {
    const auto range = rows_reached(g, hole);
    if (range.first <= range.second) reached.push_back(range);
  }
  std::sort(reached.begin(), reached.end());
  std::vector<std::pair<int, int>> merged;
  for (const auto& range : reached) {
    if (!merged.empty() && range.first <= merged.back().second + 1) {
      merged.back().second = std::max(merged.back().second, range.second);
    } else {
      merged.push_back(range);
    }
  }

  // Each reached row built with the row above it: what the holes take of
  // the row's nodes, its springs along it and up to the next row, and the
  // triangles between the two. Only row `row`'s removed nodes are counted
  // to the holes: the row above is counted where it is the lower one.
  std::vector<std::uint8_t> gone;
  for (const auto& [lo, hi] : merged) {
    for (int row = lo; row <= hi; ++row) {
      const HexLattice built = build_hex_lattice_rows(g, row, std::min(row + 2, g.rows));
      gone.assign(built.node_count(), 0);
      for (std::size_t h = 0; h < holes_.size(); ++h) {
        for (NodeId n : nodes_in_circle(built, holes_[h].centre, holes_[h].radius, built.geometry.spacing)) {
          if (gone[n] != 0) continue;
          gone[n] = 1;
          if (built.row_of[n] == row) ++removed_by_hole_[h];
        }
      }
      RowRemoval removal;
      removal.row = row;
      for (NodeId n = 0; n < built.row_start[1]; ++n) removal.nodes += gone[n];
      for (std::size_t e = 0; e < built.spring_count(); ++e) {
        const NodeId i = built.spring_i[e], j = built.spring_j[e];
        if (built.row_of[i] != row || (gone[i] == 0 && gone[j] == 0)) continue;
        ++(built.row_of[j] == row ? removal.along : removal.up);
      }
      for (std::size_t t = 0; t < built.triangle_count(); ++t) {
        const NodeId* v = &built.triangle_nodes[3 * t];
        if (gone[v[0]] != 0 || gone[v[1]] != 0 || gone[v[2]] != 0) ++removal.triangles;
      }
      if (removal.nodes + removal.along + removal.up + removal.triangles > 0) removals_.push_back(removal);
    }
  }

  nodes_before_.assign(removals_.size() + 1, 0);
  springs_before_.assign(removals_.size() + 1, 0);
  triangles_before_.assign(removals_.size() + 1, 0);
  for (std::size_t k = 0; k < removals_.size(); ++k) {
    const RowRemoval& r = removals_[k];
    nodes_before_[k + 1] = nodes_before_[k] + r.nodes;
    springs_before_[k + 1] = springs_before_[k] + r.along + r.up;
    triangles_before_[k + 1] = triangles_before_[k] + r.triangles;
  }
}

std::size_t HexPlate::removals_below(int row) const {
  return static_cast<std::size_t>(std::lower_bound(removals_.begin(), removals_.end(), row,
                                                   [](const RowRemoval& r, int value) { return r.row < value; }) -
                                  removals_.begin());
}

const HexPlate::RowRemoval* HexPlate::removal(int row) const {
  const std::size_t k = removals_below(row);
  return k < removals_.size() && removals_[k].row == row ? &removals_[k] : nullptr;
}

HexLattice HexPlate::holed(HexLattice built) const {
  if (holes_.empty()) return built;
  // Removing each hole's particles in turn, as the case build does, removes
  // their union: without_nodes keeps the order of what is left.
  std::vector<std::uint8_t> gone(built.node_count(), 0);
  bool any = false;
  for (const CircularHole& hole : holes_) {
    for (NodeId n : nodes_in_circle(built, hole.centre, hole.radius, built.geometry.spacing)) {
      gone[n] = 1;
      any = true;
    }
  }
  if (!any) return built;
  NodeSet removed;
  for (NodeId n = 0; n < gone.size(); ++n)
    if (gone[n] != 0) removed.push_back(n);
  return without_nodes(built, removed);
}

HexRowCounts HexPlate::row_counts(int row, bool up) const {
  const LatticeGeometry& g = geometry_;
  if (row < 0 || row >= g.rows) {
    throw std::invalid_argument("row " + std::to_string(row) + " is not one of the lattice's " +
                                std::to_string(g.rows));
  }
  if (up && row + 1 == g.rows) {
    throw std::invalid_argument("the top row " + std::to_string(row) + " has no row above it");
  }
  const auto nx = static_cast<std::uint64_t>(g.subdivisions);
  const std::uint64_t n = nodes_in_row(g, row);
  HexRowCounts c{n, n - 1 + (up ? 2 * nx : 0), up ? 2 * nx - 1 : 0};
  if (const RowRemoval* r = removal(row)) {
    c.nodes -= r->nodes;
    c.springs -= r->along + (up ? r->up : 0);
    c.triangles -= up ? r->triangles : 0;
  }
  return c;
}

namespace {

void check_row_begin(const LatticeGeometry& g, int row) {
  if (row < 0 || row > g.rows) {
    throw std::invalid_argument("row " + std::to_string(row) + " is not in [0, " + std::to_string(g.rows) + "]");
  }
}

}  // namespace

std::uint64_t HexPlate::row_node_begin(int row) const {
  check_row_begin(geometry_, row);
  return hex_row_node_begin(geometry_, row) - nodes_before_[removals_below(row)];
}

std::uint64_t HexPlate::row_spring_begin(int row) const {
  check_row_begin(geometry_, row);
  return hex_row_spring_begin(geometry_, row) - springs_before_[removals_below(row)];
}

std::uint64_t HexPlate::row_triangle_begin(int row) const {
  check_row_begin(geometry_, row);
  return hex_row_triangle_begin(geometry_, row) - triangles_before_[removals_below(row)];
}

LatticeCounts HexPlate::counts() const {
  const int rows = geometry_.rows;
  return {row_node_begin(rows), row_spring_begin(rows), row_triangle_begin(rows)};
}

HexLattice HexPlate::rows(int first_row, int end_row) const {
  HexLattice built = build_hex_lattice_rows(geometry_, first_row, end_row);
  // Rows no hole takes a particle of are the closed form's as built.
  for (std::size_t k = removals_below(first_row); k < removals_.size() && removals_[k].row < end_row; ++k)
    if (removals_[k].nodes > 0) return holed(std::move(built));
  return built;
}

int HexPlate::row_of_node(std::uint64_t node) const {
  if (node >= row_node_begin(geometry_.rows))
    throw std::invalid_argument("node " + std::to_string(node) + " is not in the holed lattice");
  return last_row_at_or_below(geometry_.rows, node, [&](int row) { return row_node_begin(row); });
}

int HexPlate::row_of_spring(std::uint64_t spring) const {
  if (spring >= row_spring_begin(geometry_.rows))
    throw std::invalid_argument("spring " + std::to_string(spring) + " is not in the holed lattice");
  return last_row_at_or_below(geometry_.rows, spring, [&](int row) { return row_spring_begin(row); });
}

Vec2 HexPlate::node_position(std::uint64_t node) const {
  const int row = row_of_node(node);
  const std::uint64_t k = node - row_node_begin(row);
  const RowRemoval* r = removal(row);
  if (r == nullptr || r->nodes == 0) return hex_node_position(geometry_, row, static_cast<int>(k));
  return rows(row, row + 1).position[static_cast<std::size_t>(k)];
}

HexSpringEnds HexPlate::spring_ends(std::uint64_t spring) const {
  const int row = row_of_spring(spring);
  const std::uint64_t offset = spring - row_spring_begin(row);
  if (removal(row) == nullptr) {
    // Neither this row nor the one above lost a node (that would have cost
    // this row up-links): the closed form, its ends shifted by the nodes
    // the rows below lost.
    const HexSpringEnds ends = hex_spring_ends(geometry_, row, offset);
    const std::uint64_t shift = hex_row_node_begin(geometry_, row) - row_node_begin(row);
    return {ends.i - shift, ends.j - shift};
  }
  const HexLattice built = rows(row, std::min(row + 2, geometry_.rows));
  const std::uint64_t first = row_node_begin(row);
  const auto e = static_cast<std::size_t>(offset);
  return {first + built.spring_i[e], first + built.spring_j[e]};
}

}  // namespace latdem
