#include "latdem/lattice/clipped_hex_lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "latdem/core/portable_trig.hpp"

namespace latdem {
namespace {

constexpr double kRowPitch = 0.86602540378443864676;  // sqrt(3)/2: row spacing / L
constexpr std::uint64_t kMaxNodes = 1ull << 30;
constexpr std::int32_t kNoNode = -1;

/// Twice the signed area of (a, b, c): > 0 when c lies left of a -> b.
double orientation(Vec2 a, Vec2 b, Vec2 c) {
  return cross(b - a, c - a);
}

/// The boundary's edges bucketed in square cells of side L, so a triangle
/// reads only the few edges near it (compressed rows: cell_begin, cell_edge).
class EdgeGrid {
 public:
  struct Edge {
    Vec2 a, b;
  };

  EdgeGrid(const DomainBoundary& boundary, Vec2 lower_left, double cell_side, std::size_t columns, std::size_t rows)
      : lower_left_(lower_left), inverse_cell_(1.0 / cell_side), columns_(columns), rows_(rows) {
    for (const auto& loop : boundary.loops)
      for (std::size_t k = 0; k < loop.size(); ++k) edges_.push_back({loop[k], loop[(k + 1) % loop.size()]});
    std::vector<std::size_t> count(columns * rows + 1, 0);
    for_each_cell_of_edges([&](std::size_t cell, std::size_t) { ++count[cell + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    cell_begin_ = count;
    cell_edge_.resize(count.back());
    for_each_cell_of_edges([&](std::size_t cell, std::size_t e) { cell_edge_[count[cell]++] = e; });
  }

  /// Calls visit(edge) for each edge in a cell that the box [lo, hi] touches
  /// (an edge may come more than once).
  template <class Visit>
  bool any_edge_near(Vec2 lo, Vec2 hi, Visit visit) const {
    const auto [c0, r0] = cell_of(lo);
    const auto [c1, r1] = cell_of(hi);
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c)
        for (std::size_t k = cell_begin_[r * columns_ + c]; k < cell_begin_[r * columns_ + c + 1]; ++k)
          if (visit(edges_[cell_edge_[k]])) return true;
    return false;
  }

  [[nodiscard]] bool empty_near(Vec2 lo, Vec2 hi) const {
    const auto [c0, r0] = cell_of(lo);
    const auto [c1, r1] = cell_of(hi);
    for (std::size_t r = r0; r <= r1; ++r)
      if (cell_begin_[r * columns_ + c0] != cell_begin_[r * columns_ + c1 + 1]) return false;
    return true;
  }

 private:
  [[nodiscard]] std::pair<std::size_t, std::size_t> cell_of(Vec2 p) const {
    const auto clamp = [](double v, std::size_t n) {
      return static_cast<std::size_t>(std::clamp(v, 0.0, static_cast<double>(n - 1)));
    };
    return {clamp(std::floor((p.x - lower_left_.x) * inverse_cell_), columns_),
            clamp(std::floor((p.y - lower_left_.y) * inverse_cell_), rows_)};
  }

  template <class Visit>
  void for_each_cell_of_edges(Visit visit) const {
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      const Vec2 lo{std::min(edges_[e].a.x, edges_[e].b.x), std::min(edges_[e].a.y, edges_[e].b.y)};
      const Vec2 hi{std::max(edges_[e].a.x, edges_[e].b.x), std::max(edges_[e].a.y, edges_[e].b.y)};
      const auto [c0, r0] = cell_of(lo);
      const auto [c1, r1] = cell_of(hi);
      for (std::size_t r = r0; r <= r1; ++r)
        for (std::size_t c = c0; c <= c1; ++c) visit(r * columns_ + c, e);
    }
  }

  Vec2 lower_left_;
  double inverse_cell_;
  std::size_t columns_, rows_;
  std::vector<Edge> edges_;
  std::vector<std::size_t> cell_begin_;
  std::vector<std::size_t> cell_edge_;
};

/// Whether segments pq and ab cross at a point inside both (touching,
/// overlapping along one line or meeting at an end does not count), with
/// orientations within `tolerance` of zero taken as zero.
bool cross_properly(Vec2 p, Vec2 q, Vec2 a, Vec2 b, double tolerance) {
  const double pa = orientation(p, q, a), pb = orientation(p, q, b);
  const double ap = orientation(a, b, p), aq = orientation(a, b, q);
  const auto side = [tolerance](double o) { return o > tolerance ? 1 : o < -tolerance ? -1 : 0; };
  return side(pa) * side(pb) < 0 && side(ap) * side(aq) < 0;
}

}  // namespace

std::uint64_t clipped_hex_lattice_node_estimate(const DomainBoundary& boundary, double spacing) {
  const double hexagon = 2.0 * kRowPitch * 0.5 * spacing * spacing;  // sqrt(3)/2 L^2
  const double nodes = domain_area(boundary) / hexagon + domain_perimeter(boundary) / spacing;
  // Saturate, and send NaN (an area that overflowed: inf - inf) to the top, rather than cast out of range.
  return !(nodes < 1.8e19) ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(nodes);
}

double clipped_hex_lattice_origin_spacings(Vec2 lower_left, Vec2 upper_right, const ClippedHexLatticeSpec& spec) {
  const double dx = std::max({lower_left.x - spec.origin.x, spec.origin.x - upper_right.x, 0.0});
  const double dy = std::max({lower_left.y - spec.origin.y, spec.origin.y - upper_right.y, 0.0});
  return std::hypot(dx, dy) / spec.spacing;  // inf only beyond the doubles, nan for a nan origin
}

Triangulation build_clipped_hex_lattice(const DomainBoundary& boundary, const ClippedHexLatticeSpec& spec) {
  const double L = spec.spacing;
  if (!(std::isfinite(L) && L > 0.0))
    throw std::invalid_argument(fmt::format("lattice.spacing must be finite and > 0 m, got {}", L));
  if (!std::isfinite(spec.angle_degrees))
    throw std::invalid_argument(fmt::format("lattice.angle must be finite (degrees), got {}", spec.angle_degrees));
  if (!(std::isfinite(spec.origin.x) && std::isfinite(spec.origin.y)))
    throw std::invalid_argument("lattice.origin must be finite");
  if (boundary.loops.empty()) throw std::invalid_argument("the domain has no boundary loop");
  if (clipped_hex_lattice_node_estimate(boundary, L) > kMaxNodes) {
    throw std::invalid_argument(
        fmt::format("lattice.spacing = {} m gives more than 2^30 nodes on this domain: use a larger spacing", L));
  }

  const DomainLocator locator(boundary);
  const Vec2 lo = locator.lower_left(), hi = locator.upper_right();
  // Node indices count spacings from the origin, and positions are the
  // origin plus up to that many spacings: far off, they would overflow the
  // integer casts below, and lose their regularity to rounding well before.
  const double origin_spacings = clipped_hex_lattice_origin_spacings(lo, hi, spec);
  if (!(origin_spacings <= kMaxOriginSpacings)) {
    throw std::invalid_argument(
        fmt::format("lattice.origin ({}, {}) m lies {:.3g} spacings from the domain's bounding box; at most 1e6 are "
                    "allowed: put the node nearer the domain",
                    spec.origin.x, spec.origin.y, origin_spacings));
  }
  const CosSin turn = cos_sin_of_degrees(spec.angle_degrees);
  // Lattice coordinates (x', y') turned back by the angle: p = origin + R q.
  const auto to_world = [&](Vec2 q) {
    return Vec2{spec.origin.x + (turn.c * q.x - turn.s * q.y), spec.origin.y + (turn.s * q.x + turn.c * q.y)};
  };
  const auto to_lattice = [&](Vec2 p) {
    const Vec2 d = p - spec.origin;
    return Vec2{turn.c * d.x + turn.s * d.y, -turn.s * d.x + turn.c * d.y};
  };
  // Node (i, j): x' = (i + j/2) L, y' = j sqrt(3)/2 L. The candidates cover
  // the domain's bounding box turned into lattice coordinates, a row more on
  // every side.
  double j_min = std::numeric_limits<double>::infinity(), j_max = -j_min;
  double x_min = j_min, x_max = j_max;
  for (const Vec2 corner : {lo, Vec2{hi.x, lo.y}, hi, Vec2{lo.x, hi.y}}) {
    const Vec2 q = to_lattice(corner);
    j_min = std::min(j_min, q.y / (kRowPitch * L));
    j_max = std::max(j_max, q.y / (kRowPitch * L));
    x_min = std::min(x_min, q.x / L);
    x_max = std::max(x_max, q.x / L);
  }
  const auto j0 = static_cast<long long>(std::floor(j_min)) - 1, j1 = static_cast<long long>(std::ceil(j_max)) + 1;
  const auto i0 = static_cast<long long>(std::floor(x_min - 0.5 * static_cast<double>(j1))) - 1;
  const auto i1 = static_cast<long long>(std::ceil(x_max - 0.5 * static_cast<double>(j0))) + 1;
  const auto columns = static_cast<std::size_t>(i1 - i0 + 1), rows = static_cast<std::size_t>(j1 - j0 + 1);
  if (static_cast<double>(columns) * static_cast<double>(rows) > 8.0 * static_cast<double>(kMaxNodes)) {
    throw std::invalid_argument(
        fmt::format("lattice.spacing = {} m needs more than 2^33 candidate nodes over the domain's bounding box", L));
  }

  // Every candidate node's place and whether it is in the domain.
  const double tolerance = 1e-9 * L;
  std::vector<Vec2> place(columns * rows);
  std::vector<std::uint8_t> where(columns * rows);  // DomainLocator::Where
  for (std::size_t r = 0; r < rows; ++r) {
    const double j = static_cast<double>(j0 + static_cast<long long>(r));
    for (std::size_t c = 0; c < columns; ++c) {
      const double i = static_cast<double>(i0 + static_cast<long long>(c));
      const std::size_t n = r * columns + c;
      place[n] = to_world({(i + 0.5 * j) * L, (j * kRowPitch) * L});
      where[n] = static_cast<std::uint8_t>(locator.locate(place[n], tolerance));
    }
  }

  const auto grid_side = [&](double extent) {
    return static_cast<std::size_t>(std::clamp(std::ceil(extent / L), 1.0, 4096.0));
  };
  const std::size_t grid_columns = grid_side(hi.x - lo.x), grid_rows = grid_side(hi.y - lo.y);
  const EdgeGrid grid(
      boundary, lo,
      std::max((hi.x - lo.x) / static_cast<double>(grid_columns), (hi.y - lo.y) / static_cast<double>(grid_rows)),
      grid_columns, grid_rows);
  const double area_tolerance = 1e-9 * L * L;
  const auto outside = [&](Vec2 p) { return locator.locate(p, tolerance) == DomainLocator::Where::outside; };
  const auto inside_domain = [&](std::size_t a, std::size_t b, std::size_t c) {
    const std::size_t corner[3] = {a, b, c};
    bool all_strictly_inside = true;
    for (std::size_t n : corner) {
      if (where[n] == static_cast<std::uint8_t>(DomainLocator::Where::outside)) return false;
      all_strictly_inside &= where[n] == static_cast<std::uint8_t>(DomainLocator::Where::inside);
    }
    const Vec2 p[3] = {place[a], place[b], place[c]};
    const Vec2 box_lo{std::min({p[0].x, p[1].x, p[2].x}), std::min({p[0].y, p[1].y, p[2].y})};
    const Vec2 box_hi{std::max({p[0].x, p[1].x, p[2].x}), std::max({p[0].y, p[1].y, p[2].y})};
    if (all_strictly_inside && grid.empty_near(box_lo, box_hi)) return true;
    // Near the boundary: a thin notch or a small hole may pass between
    // corners that are all in the domain.
    if (outside((1.0 / 3.0) * (p[0] + p[1] + p[2]))) return false;
    for (int k = 0; k < 3; ++k)
      if (outside(0.5 * (p[k] + p[(k + 1) % 3]))) return false;
    const bool blocked = grid.any_edge_near(box_lo, box_hi, [&](const EdgeGrid::Edge& e) {
      for (int k = 0; k < 3; ++k)
        if (cross_properly(p[k], p[(k + 1) % 3], e.a, e.b, area_tolerance)) return true;
      for (const Vec2 v : {e.a, e.b}) {
        if (orientation(p[0], p[1], v) > area_tolerance && orientation(p[1], p[2], v) > area_tolerance &&
            orientation(p[2], p[0], v) > area_tolerance)
          return true;
      }
      return false;
    });
    return !blocked;
  };

  // The triangles kept, as candidate indices; then their nodes in band order.
  std::vector<std::size_t> kept;
  for (std::size_t r = 0; r + 1 < rows; ++r) {
    for (std::size_t c = 0; c + 1 < columns; ++c) {
      const std::size_t n00 = r * columns + c, n10 = n00 + 1, n01 = n00 + columns, n11 = n01 + 1;
      // (i, j)(i+1, j)(i, j+1) points up, (i+1, j)(i+1, j+1)(i, j+1) down: both counter-clockwise.
      if (inside_domain(n00, n10, n01)) kept.insert(kept.end(), {n00, n10, n01});
      if (inside_domain(n10, n11, n01)) kept.insert(kept.end(), {n10, n11, n01});
    }
  }
  if (kept.empty()) {
    throw std::invalid_argument(
        fmt::format("the domain holds no whole triangle of a hex lattice of spacing {} m: refine lattice.spacing", L));
  }
  std::vector<std::int32_t> id(columns * rows, kNoNode);
  std::vector<std::size_t> used;
  for (std::size_t n : kept) {
    if (id[n] == kNoNode) {
      id[n] = 0;
      used.push_back(n);
    }
  }
  struct Keyed {
    double band;
    Vec2 p;
    std::size_t candidate;
  };
  std::vector<Keyed> order;
  order.reserve(used.size());
  for (std::size_t n : used) order.push_back({std::floor(place[n].y / L), place[n], n});
  std::sort(order.begin(), order.end(), [](const Keyed& a, const Keyed& b) {
    return a.band != b.band ? a.band < b.band : a.p.x != b.p.x ? a.p.x < b.p.x : a.p.y < b.p.y;
  });
  std::vector<Vec2> position(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    position[k] = order[k].p;
    id[order[k].candidate] = static_cast<std::int32_t>(k);
  }
  std::vector<NodeId> triangles(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) triangles[k] = static_cast<NodeId>(id[kept[k]]);
  return triangulation_from_triangles(std::move(position), std::move(triangles));
}

}  // namespace latdem
