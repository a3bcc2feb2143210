#include "latdem/lattice/random_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// CGAL only here, never in a header: the engine's users need not see it.
// Its headers do not pass -Wconversion -Wshadow -Wpedantic; from /usr/include
// they are system headers and quiet anyway, the pragmas cover a CGAL found
// elsewhere (CGAL_DIR).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#pragma GCC diagnostic pop

#include "latdem/fracture/counter_rng.hpp"

namespace latdem {
namespace {

// The mean Delaunay edge length of the lattice over its minimum distance r:
// r = spacing / kMeanEdgeOverMinDistance makes the mean edge `spacing`.
// Measured (a throwaway program over build_random_lattice, all edges, the
// boundary's included) on 1 x 1 m lattices of about 1e6 nodes, r = 7.9e-4 m
// (0.1 % of the edges on the boundary), seeds 1 to 8: mean edge / r =
// 1.41836 ... 1.41899, mean 1.41871. The ratio does not depend on the scale,
// only on the algorithm: 30 candidates per node, uniform in the annulus's area.
// The same constant gives mean edge / spacing = 0.9945 ... 1.0073 on lattices
// of 200 to 140 000 nodes (1 x 1, 1 x 0.5, 0.4 x 0.1, 0.3 x 0.05 m, 3 seeds
// each); test_random_lattice.cpp checks 3 %.
constexpr double kMeanEdgeOverMinDistance = 1.4187;

// Nodes = kNodesPerMinDistanceSquared * area / r^2 + kNodesPerPerimeterOverMinDistance
// * perimeter / r, fitted to 1 x 1 m lattices of 1.0e6 and 1.26e4 nodes (the
// boundary layer is denser than the bulk); within 3 % of the count on
// lattices of 90 to 1e6 nodes, 2 x 0.01 m strips included.
constexpr double kNodesPerMinDistanceSquared = 0.61494;
constexpr double kNodesPerPerimeterOverMinDistance = 0.344;

// Bridson's number of candidates around a node before it retires: with 30 no
// empty disc of radius 2r survives in practice (but about 10 % of the
// Delaunay circumradii exceed r: the sample is not maximal in the strict sense).
constexpr int kCandidatesPerNode = 30;

// The generator's stream for lattice positions: an id no spring id reaches,
// so a lattice and its springs' strengths drawn from one seed are unrelated.
constexpr std::uint64_t kPositionStream = 0xffffffff00000001ull;

constexpr double kMaxNodes = 1073741824.0;  // 2^30

void require_positive_length(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string("random lattice: ") + name + " must be finite and > 0 m, got " +
                                std::to_string(value));
  }
}

void check(const RandomLatticeSpec& spec) {
  require_positive_length(spec.length, "length");
  require_positive_length(spec.height, "height");
  require_positive_length(spec.spacing, "spacing");
  const double smaller_side = std::min(spec.length, spec.height);
  if (spec.spacing > smaller_side) {
    throw std::invalid_argument("random lattice: spacing must be in (0, min(length, height)] = (0, " +
                                std::to_string(smaller_side) + "] m, got " + std::to_string(spec.spacing));
  }
  const auto estimate = static_cast<double>(random_lattice_node_estimate(spec));
  if (!(estimate <= kMaxNodes)) {
    throw std::invalid_argument("random lattice: spacing " + std::to_string(spec.spacing) + " m gives about " +
                                std::to_string(estimate) + " nodes on " + std::to_string(spec.length) + " x " +
                                std::to_string(spec.height) + " m; at most 2^30 are allowed (spacing >= " +
                                std::to_string(spec.spacing * std::sqrt(estimate / kMaxNodes)) + " m)");
  }
}

/// Subdivisions of a side of the rectangle: as near the spacing as the
/// minimum distance allows, r < side / n < 2r. The lower bound keeps
/// neighbouring boundary nodes r apart (with 1e-9 to spare for the rounding
/// of k * side / n); the upper bound keeps interior nodes off the side (a node
/// r from both ends of a segment shorter than 2r is at least
/// sqrt(r^2 - (side / 2n)^2) > 0 from it). An n in between always exists,
/// since side >= spacing > 1.4 r. Only sides shorter than about 3 spacings
/// need the bounds: otherwise side / n is within 25 % of the spacing.
std::uint64_t side_subdivisions(double side, double spacing, double r) {
  auto n = static_cast<std::uint64_t>(std::max(1.0, std::round(side / spacing)));
  while (n > 1 && side / static_cast<double>(n) < r * (1.0 + 1e-9)) --n;
  while (!(side / static_cast<double>(n) < 2.0 * r)) ++n;
  return n;
}

/// The nodes on the four sides, corners included, each exactly on its side.
std::vector<Vec2> boundary_nodes(const RandomLatticeSpec& spec, double r) {
  const double H = spec.length, B = spec.height;
  const std::uint64_t nx = side_subdivisions(H, spec.spacing, r);
  const std::uint64_t ny = side_subdivisions(B, spec.spacing, r);
  // k * side / n, with the last node set to the side's end (n * side / n
  // need not round back to side).
  auto along = [](std::uint64_t k, std::uint64_t n, double side) {
    return k == n ? side : static_cast<double>(k) * side / static_cast<double>(n);
  };
  std::vector<Vec2> nodes;
  nodes.reserve(2 * (nx + ny));
  for (std::uint64_t k = 0; k <= nx; ++k) nodes.push_back({along(k, nx, H), 0.0});
  for (std::uint64_t k = 0; k <= nx; ++k) nodes.push_back({along(k, nx, H), B});
  for (std::uint64_t k = 1; k < ny; ++k) nodes.push_back({0.0, along(k, ny, B)});
  for (std::uint64_t k = 1; k < ny; ++k) nodes.push_back({H, along(k, ny, B)});
  return nodes;
}

/// Bridson's background grid: square cells of side about r / 1.5, whose
/// diagonal (0.943 r) is shorter than r, so a cell holds at most one node; it
/// stores that node's position (NaN when empty: a NaN distance passes every
/// test). Cell (i, j) holds the x with trunc(x * 1.5 / r) = i: any monotone
/// rule would do, as long as insert and is_free use the same.
class DiscGrid {
 public:
  DiscGrid(double length, double height, double r)
      : cells_per_metre_(1.5 / r),
        r2_(r * r),
        reach_(r),
        columns_(static_cast<std::size_t>(length * cells_per_metre_) + 1),
        rows_(static_cast<std::size_t>(height * cells_per_metre_) + 1),
        node_(columns_ * rows_, Vec2{std::numeric_limits<double>::quiet_NaN(), 0.0}) {}

  void insert(Vec2 p) { node_[row(p.y) * columns_ + column(p.x)] = p; }

  /// Whether no node is closer than r to p (the cells within r of it: 4 x 4).
  [[nodiscard]] bool is_free(Vec2 p) const {
    const std::size_t i0 = column(std::max(0.0, p.x - reach_)), i1 = column(p.x + reach_);
    const std::size_t j0 = row(std::max(0.0, p.y - reach_)), j1 = row(p.y + reach_);
    for (std::size_t j = j0; j <= j1; ++j) {
      const Vec2* line = &node_[j * columns_];
      for (std::size_t i = i0; i <= i1; ++i) {
        const Vec2 d = line[i] - p;
        if (dot(d, d) < r2_) return false;
      }
    }
    return true;
  }

 private:
  // x >= 0 here, so truncation is the floor (and exact on every machine).
  [[nodiscard]] std::size_t column(double x) const {
    return std::min(static_cast<std::size_t>(x * cells_per_metre_), columns_ - 1);
  }
  [[nodiscard]] std::size_t row(double y) const {
    return std::min(static_cast<std::size_t>(y * cells_per_metre_), rows_ - 1);
  }

  double cells_per_metre_, r2_, reach_;
  std::size_t columns_, rows_;
  std::vector<Vec2> node_;
};

/// Bridson (2007), "Fast Poisson disk sampling in arbitrary dimensions":
/// starting from the boundary nodes (all active), take a random active node,
/// try up to 30 candidates uniform in its annulus r <= d < 2r; keep the first
/// inside the rectangle and at least r from every node, or retire the node
/// when none is. Appends the interior nodes to `nodes`. The annulus is
/// sampled by rejection from the square [-2r, 2r]^2 (acceptance 3 pi / 16),
/// so only IEEE-exact operations decide a position.
void fill_poisson_disc(const RandomLatticeSpec& spec, double r, std::vector<Vec2>& nodes) {
  const double H = spec.length, B = spec.height;
  DiscGrid grid(H, B, r);
  std::vector<NodeId> active;
  active.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    grid.insert(nodes[k]);
    active.push_back(static_cast<NodeId>(k));
  }
  std::uint64_t draw = 0;
  while (!active.empty()) {
    // A uniform index: the top 32 bits of the draw scaled to the list's length.
    const std::size_t pick = ((counter_draw(spec.seed, kPositionStream, draw++) >> 32) * active.size()) >> 32;
    const Vec2 centre = nodes[active[pick]];
    bool placed = false;
    for (int attempt = 0; attempt < kCandidatesPerNode && !placed; ++attempt) {
      Vec2 d;
      double d2;
      do {
        d = {4.0 * counter_uniform(spec.seed, kPositionStream, draw) - 2.0,
             4.0 * counter_uniform(spec.seed, kPositionStream, draw + 1) - 2.0};
        draw += 2;
        d2 = dot(d, d);
      } while (!(d2 >= 1.0 && d2 < 4.0));
      const Vec2 q = centre + r * d;
      if (!(q.x > 0.0 && q.x < H && q.y > 0.0 && q.y < B) || !grid.is_free(q)) continue;
      grid.insert(q);
      active.push_back(static_cast<NodeId>(nodes.size()));
      nodes.push_back(q);
      placed = true;
    }
    if (!placed) {
      active[pick] = active.back();
      active.pop_back();
    }
  }
}

/// Nodes ordered by row band floor(y / spacing), then x, then y (a strict
/// order on distinct points, so the order is unique).
void sort_by_band(std::vector<Vec2>& nodes, double spacing) {
  struct Keyed {
    double band;
    Vec2 p;
  };
  std::vector<Keyed> keyed(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) keyed[k] = {std::floor(nodes[k].y / spacing), nodes[k]};
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.band != b.band ? a.band < b.band : a.p.x != b.p.x ? a.p.x < b.p.x : a.p.y < b.p.y;
  });
  for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k] = keyed[k].p;
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_2<
    Kernel, CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<NodeId, Kernel>>>;

/// Where four nodes are cocircular both diagonals are Delaunay and CGAL's
/// choice depends on its insertion order (a shuffle and a median sort, whose
/// ties follow the standard library). Make the choice canonical: in every
/// cocircular quad keep the diagonal at the quad's lowest node id. Each flip
/// lowers the sum over such diagonals of their lower end's id, so this ends;
/// its fixed point in a cocircular polygon is the fan from its lowest node.
/// Random nodes are cocircular with probability 0; the boundary nodes of a
/// rectangle only one spacing high can be (two above two). A flip rewires
/// two faces in place, so the edge iterator stays valid but may miss an edge
/// or see one twice: passes repeat until one flips nothing.
void canonical_cocircular_diagonals(Delaunay& dt) {
  const auto incircle = dt.geom_traits().side_of_oriented_circle_2_object();
  for (bool flipped = true; flipped;) {
    flipped = false;
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
      const Delaunay::Face_handle f = e->first;
      const int i = e->second;
      const Delaunay::Face_handle g = f->neighbor(i);
      if (dt.is_infinite(f) || dt.is_infinite(g)) continue;
      const Delaunay::Vertex_handle a = f->vertex(i), b = f->vertex(Delaunay::cw(i)), c = f->vertex(Delaunay::ccw(i));
      const Delaunay::Vertex_handle d = dt.mirror_vertex(f, i);
      if (incircle(a->point(), b->point(), c->point(), d->point()) != CGAL::ON_ORIENTED_BOUNDARY) continue;
      if (std::min(a->info(), d->info()) < std::min(b->info(), c->info())) {
        dt.flip(f, i);
        flipped = true;
      }
    }
  }
}

/// The Delaunay triangles of `nodes` (node ids into it), each counter-clockwise
/// from its lowest id, sorted: a function of the node set alone.
std::vector<NodeId> delaunay_triangles(const std::vector<Vec2>& nodes) {
  std::vector<std::pair<Kernel::Point_2, NodeId>> points;
  points.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
    points.emplace_back(Kernel::Point_2(nodes[k].x, nodes[k].y), static_cast<NodeId>(k));
  Delaunay dt(points.begin(), points.end());
  points = {};
  canonical_cocircular_diagonals(dt);

  struct Triangle {
    NodeId n[3];
  };
  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    Triangle t{{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}};  // CGAL: counter-clockwise
    std::rotate(t.n, std::min_element(t.n, t.n + 3), t.n + 3);
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end(), [](const Triangle& x, const Triangle& y) {
    return std::lexicographical_compare(x.n, x.n + 3, y.n, y.n + 3);
  });
  std::vector<NodeId> out;
  out.reserve(3 * triangles.size());
  for (const Triangle& t : triangles) out.insert(out.end(), t.n, t.n + 3);
  return out;
}

}  // namespace

double random_lattice_min_distance(double spacing) {
  return spacing / kMeanEdgeOverMinDistance;
}

std::uint64_t random_lattice_node_estimate(const RandomLatticeSpec& spec) {
  const double r = random_lattice_min_distance(spec.spacing);
  const double area = spec.length * spec.height;
  const double perimeter = 2.0 * (spec.length + spec.height);
  const double nodes = kNodesPerMinDistanceSquared * area / (r * r) + kNodesPerPerimeterOverMinDistance * perimeter / r;
  // Saturate (and send NaN to the top) rather than cast out of range.
  if (!(nodes < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(nodes);
}

Triangulation build_random_lattice(const RandomLatticeSpec& spec) {
  check(spec);
  const double r = random_lattice_min_distance(spec.spacing);
  std::vector<Vec2> nodes = boundary_nodes(spec, r);
  fill_poisson_disc(spec, r, nodes);
  sort_by_band(nodes, spec.spacing);
  std::vector<NodeId> triangles = delaunay_triangles(nodes);
  return triangulation_from_triangles(std::move(nodes), std::move(triangles));
}

}  // namespace latdem
