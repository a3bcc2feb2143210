#include "latdem/lattice/random_lattice.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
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
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#pragma GCC diagnostic pop

#include "latdem/core/counter_rng.hpp"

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

// Lattices of fewer nodes are triangulated whole (CGAL holds about 200 B a
// node while it works); larger ones strip by strip of at least this many rows.
constexpr std::size_t kWholeDelaunayNodes = 200000;
constexpr std::size_t kLeastStripRows = 64;

constexpr double kMaxNodes = 1073741824.0;  // 2^30
// A square of 2^30 nodes needs 3.7 * 2^30 sampling cells; a domain whose
// bounding box is mostly empty (a thin diagonal strip) may need more.
constexpr double kMaxGridCells = 4294967296.0;  // 2^32

// Candidates within this fraction of r of a boundary edge count as on it and
// are refused: it keeps every interior node off the boundary by more than the
// rounding of the point-in-domain test (and the rounding of a slanted edge's
// nodes), so none falls just outside.
constexpr double kBoundaryClearance = 1e-9;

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

/// The nodes on a domain's loops, in loop order (the order in which they seed
/// the sampling), and the boundary edges between consecutive ones. Each loop
/// edge is cut into side_subdivisions pieces, counted from its lower end in
/// (x, y) so that an edge gives the same nodes whichever way a loop runs it
/// (and a rectangle's sides the nodes of boundary_nodes above). An edge
/// shorter than r is one piece: its ends are corners, and corners are kept.
struct BoundaryChain {
  std::vector<Vec2> nodes;
  std::vector<std::array<Vec2, 2>> edges;
};

BoundaryChain boundary_chain(const DomainBoundary& boundary, double spacing, double r) {
  BoundaryChain chain;
  for (const auto& loop : boundary.loops) {
    std::vector<Vec2> ring;  // this loop's nodes in its own order
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Vec2 from = loop[k], to = loop[(k + 1) % loop.size()];
      if (from.x == to.x && from.y == to.y) continue;  // a vertex given twice: one node, no edge
      ring.push_back(from);
      const bool forward = from.x != to.x ? from.x < to.x : from.y < to.y;
      const Vec2 low = forward ? from : to, d = forward ? to - from : from - to;
      const std::uint64_t n = side_subdivisions(norm(d), spacing, r);
      const auto pieces = static_cast<double>(n);
      for (std::uint64_t j = 1; j < n; ++j) {
        const auto step = static_cast<double>(forward ? j : n - j);
        ring.push_back({low.x + step * d.x / pieces, low.y + step * d.y / pieces});
      }
    }
    for (std::size_t k = 0; k < ring.size(); ++k) chain.edges.push_back({ring[k], ring[(k + 1) % ring.size()]});
    chain.nodes.insert(chain.nodes.end(), ring.begin(), ring.end());
  }
  // Loops may share a vertex (a domain pinched at a point): one node there.
  std::vector<std::size_t> order(chain.nodes.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  const auto& p = chain.nodes;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a].x != p[b].x ? p[a].x < p[b].x : p[a].y < p[b].y; });
  std::vector<bool> repeat(p.size(), false);
  for (std::size_t k = 1; k < order.size(); ++k)
    repeat[order[k]] = p[order[k]].x == p[order[k - 1]].x && p[order[k]].y == p[order[k - 1]].y;
  std::vector<Vec2> unique;
  unique.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!repeat[k]) unique.push_back(p[k]);
  chain.nodes = std::move(unique);
  return chain;
}

/// Bridson's background grid over the box [lower_left, upper_right]: square
/// cells of side about r / 1.5, whose diagonal (0.943 r) is shorter than r,
/// so a cell holds at most one node of nodes r apart; it stores that node's
/// position (NaN when empty: a NaN distance passes every test). Cell (i, j)
/// holds the x with trunc((x - x0) * 1.5 / r) = i: any monotone rule would
/// do, as long as insert and is_free use the same. Boundary nodes of a domain
/// may be closer than r (a notch narrower than r, a sharp corner): a second
/// node in a cell goes to a side table, looked up only for cells flagged as
/// crowded (an interior node, r from every node, never crowds a cell).
class DiscGrid {
 public:
  DiscGrid(Vec2 lower_left, Vec2 upper_right, double r)
      : origin_(lower_left),
        cells_per_metre_(1.5 / r),
        r2_(r * r),
        reach_(r),
        columns_(static_cast<std::size_t>((upper_right.x - lower_left.x) * cells_per_metre_) + 1),
        rows_(static_cast<std::size_t>((upper_right.y - lower_left.y) * cells_per_metre_) + 1),
        node_(columns_ * rows_, Vec2{std::numeric_limits<double>::quiet_NaN(), 0.0}) {}

  void insert(Vec2 p) {
    const std::size_t cell = row(p.y) * columns_ + column(p.x);
    if (std::isnan(node_[cell].x)) {
      node_[cell] = p;
      return;
    }
    if (crowded_.empty()) crowded_.assign(node_.size(), false);
    crowded_[cell] = true;
    extra_.emplace(cell, p);
  }

  /// Whether no node is closer than r to p (the cells within r of it: 4 x 4).
  [[nodiscard]] bool is_free(Vec2 p) const {
    const std::size_t i0 = column(p.x - reach_), i1 = column(p.x + reach_);
    const std::size_t j0 = row(p.y - reach_), j1 = row(p.y + reach_);
    for (std::size_t j = j0; j <= j1; ++j) {
      const Vec2* line = &node_[j * columns_];
      for (std::size_t i = i0; i <= i1; ++i) {
        const Vec2 d = line[i] - p;
        if (dot(d, d) < r2_) return false;
      }
    }
    if (crowded_.empty()) return true;
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        if (!crowded_[j * columns_ + i]) continue;
        const auto [first, last] = extra_.equal_range(j * columns_ + i);
        for (auto e = first; e != last; ++e) {
          const Vec2 d = e->second - p;
          if (dot(d, d) < r2_) return false;
        }
      }
    }
    return true;
  }

 private:
  // x - x0 >= 0 after the max, so truncation is the floor (and exact on every
  // machine). For the rectangle x0 = 0, and x - 0 == x.
  [[nodiscard]] std::size_t column(double x) const {
    return std::min(static_cast<std::size_t>(std::max(0.0, x - origin_.x) * cells_per_metre_), columns_ - 1);
  }
  [[nodiscard]] std::size_t row(double y) const {
    return std::min(static_cast<std::size_t>(std::max(0.0, y - origin_.y) * cells_per_metre_), rows_ - 1);
  }

  Vec2 origin_;
  double cells_per_metre_, r2_, reach_;
  std::size_t columns_, rows_;
  std::vector<Vec2> node_;
  std::vector<bool> crowded_;               ///< empty until a cell gets a second node
  std::multimap<std::size_t, Vec2> extra_;  ///< the second and later nodes of crowded cells
};

/// Bridson (2007), "Fast Poisson disk sampling in arbitrary dimensions":
/// starting from the boundary nodes (all active), take a random active node,
/// try up to 30 candidates uniform in its annulus r <= d < 2r; keep the first
/// inside the domain and at least r from every node, or retire the node
/// when none is. Appends the interior nodes to `nodes`. The annulus is
/// sampled by rejection from the square [-2r, 2r]^2 (acceptance 3 pi / 16),
/// so only IEEE-exact operations decide a position.
template <class Inside>
void fill_poisson_disc(std::uint64_t seed, double r, DiscGrid& grid, const Inside& inside, std::vector<Vec2>& nodes) {
  std::vector<NodeId> active;
  active.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    grid.insert(nodes[k]);
    active.push_back(static_cast<NodeId>(k));
  }
  std::uint64_t draw = 0;
  while (!active.empty()) {
    // A uniform index: the top 32 bits of the draw scaled to the list's length.
    const std::size_t pick = ((counter_draw(seed, kPositionStream, draw++) >> 32) * active.size()) >> 32;
    const Vec2 centre = nodes[active[pick]];
    bool placed = false;
    for (int attempt = 0; attempt < kCandidatesPerNode && !placed; ++attempt) {
      Vec2 d;
      double d2;
      do {
        d = {4.0 * counter_uniform(seed, kPositionStream, draw) - 2.0,
             4.0 * counter_uniform(seed, kPositionStream, draw + 1) - 2.0};
        draw += 2;
        d2 = dot(d, d);
      } while (!(d2 >= 1.0 && d2 < 4.0));
      const Vec2 q = centre + r * d;
      // Both tests are pure, so their order changes no result; the grid's,
      // first, rejects most candidates and is the cheaper on a domain.
      if (!grid.is_free(q) || !inside(q)) continue;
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

/// Faces of the triangulation: how many boundary edges separate each from the
/// unbounded outside (CGAL's "mark_domains" example). Odd: inside the domain.
struct FaceNesting {
  int level = -1;
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<NodeId, Kernel>;
using FaceBase =
    CGAL::Constrained_triangulation_face_base_2<Kernel, CGAL::Triangulation_face_base_with_info_2<FaceNesting, Kernel>>;
// Boundary edges that cross would need a new vertex at the crossing: refused
// (the domain's loops never cross; rounding to doubles could only make them
// cross where a feature is about 1e-16 of the domain's size).
using ConstrainedDelaunay =
    CGAL::Constrained_Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>,
                                               CGAL::No_constraint_intersection_requiring_constructions_tag>;

/// Where four nodes are cocircular both diagonals are Delaunay and CGAL's
/// choice depends on its insertion order (a shuffle and a median sort, whose
/// ties follow the standard library). Make the choice canonical: in every
/// cocircular quad not split by a boundary edge keep the diagonal at the
/// quad's lowest node id. Each flip lowers the sum over such diagonals of
/// their lower end's id, so this ends; its fixed point in a cocircular polygon
/// is the fan from its lowest node. Random nodes are cocircular with
/// probability 0; the boundary nodes of a rectangle only one spacing high can
/// be (two above two). A flip rewires two faces in place, so the edge iterator
/// stays valid but may miss an edge or see one twice: passes repeat until one
/// flips nothing.
void canonical_cocircular_diagonals(ConstrainedDelaunay& dt) {
  const auto incircle = dt.geom_traits().side_of_oriented_circle_2_object();
  for (bool flipped = true; flipped;) {
    flipped = false;
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
      ConstrainedDelaunay::Face_handle f = e->first;
      const int i = e->second;
      const ConstrainedDelaunay::Face_handle g = f->neighbor(i);
      if (dt.is_infinite(f) || dt.is_infinite(g) || f->is_constrained(i)) continue;
      const ConstrainedDelaunay::Vertex_handle a = f->vertex(i), b = f->vertex(ConstrainedDelaunay::cw(i)),
                                               c = f->vertex(ConstrainedDelaunay::ccw(i));
      const ConstrainedDelaunay::Vertex_handle d = dt.mirror_vertex(f, i);
      if (incircle(a->point(), b->point(), c->point(), d->point()) != CGAL::ON_ORIENTED_BOUNDARY) continue;
      if (std::min(a->info(), d->info()) < std::min(b->info(), c->info())) {
        dt.flip(f, i);
        flipped = true;
      }
    }
  }
}

/// Nesting levels of all faces: 0 for those reached from the infinite face
/// without crossing a boundary edge, one more across each.
void mark_nesting(ConstrainedDelaunay& dt) {
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info().level = -1;
  std::vector<ConstrainedDelaunay::Edge> border;  // edges to cross once their region is done
  auto flood = [&](ConstrainedDelaunay::Face_handle start, int level) {
    std::vector<ConstrainedDelaunay::Face_handle> stack{start};
    while (!stack.empty()) {
      const ConstrainedDelaunay::Face_handle f = stack.back();
      stack.pop_back();
      if (f->info().level != -1) continue;
      f->info().level = level;
      for (int i = 0; i < 3; ++i) {
        const ConstrainedDelaunay::Face_handle n = f->neighbor(i);
        if (n->info().level != -1) continue;
        if (f->is_constrained(i)) {
          border.emplace_back(f, i);
        } else {
          stack.push_back(n);
        }
      }
    }
  };
  flood(dt.infinite_face(), 0);
  // First in, first out: regions are reached in order of their level (any
  // order gives the same parity, which is all that is read).
  for (std::size_t k = 0; k < border.size(); ++k) {
    const ConstrainedDelaunay::Face_handle n = border[k].first->neighbor(border[k].second);
    if (n->info().level == -1) flood(n, border[k].first->info().level + 1);
  }
}

/// The ids of each boundary edge's ends in `nodes` (by position: nodes
/// sorted by (x, y), searched).
std::vector<std::array<NodeId, 2>> boundary_edge_ids(const std::vector<Vec2>& nodes,
                                                     const std::vector<std::array<Vec2, 2>>& edges) {
  std::vector<NodeId> by_position(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) by_position[k] = static_cast<NodeId>(k);
  const auto less = [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; };
  std::sort(by_position.begin(), by_position.end(), [&](NodeId a, NodeId b) { return less(nodes[a], nodes[b]); });
  const auto id_of = [&](Vec2 p) {
    return *std::lower_bound(by_position.begin(), by_position.end(), p,
                             [&](NodeId a, Vec2 q) { return less(nodes[a], q); });
  };
  std::vector<std::array<NodeId, 2>> ids;
  ids.reserve(edges.size());
  for (const auto& e : edges) ids.push_back({id_of(e[0]), id_of(e[1])});
  return ids;
}

/// The constrained Delaunay triangulation of the nodes `held` (ids into
/// `nodes`, ascending; each vertex's info its id) with the boundary edges
/// `constraints` (ids of held nodes), its cocircular diagonals made canonical.
void triangulate_constrained(ConstrainedDelaunay& dt, const std::vector<Vec2>& nodes, const std::vector<NodeId>& held,
                             const std::vector<std::array<NodeId, 2>>& constraints) {
  {
    std::vector<std::pair<Kernel::Point_2, NodeId>> points;
    points.reserve(held.size());
    for (const NodeId n : held) points.emplace_back(Kernel::Point_2(nodes[n].x, nodes[n].y), n);
    dt.insert(points.begin(), points.end());
  }
  std::vector<ConstrainedDelaunay::Vertex_handle> vertex(held.size());
  const auto local = [&](NodeId n) {
    return static_cast<std::size_t>(std::lower_bound(held.begin(), held.end(), n) - held.begin());
  };
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) vertex[local(v->info())] = v;
  try {
    for (const auto& c : constraints) dt.insert_constraint(vertex[local(c[0])], vertex[local(c[1])]);
  } catch (const ConstrainedDelaunay::Intersection_of_constraints_exception&) {
    throw std::invalid_argument("random lattice: the domain's boundary crosses itself");
  }
  canonical_cocircular_diagonals(dt);
}

/// The inside faces (an odd nesting level) whose lowest node `keep` takes,
/// each counter-clockwise from its lowest id, sorted: a function of the node
/// set and the edges alone.
template <class Keep>
std::vector<NodeId> inside_triangles(const ConstrainedDelaunay& dt, const Keep& keep) {
  struct Triangle {
    NodeId n[3];
  };
  std::vector<Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (f->info().level % 2 != 1) continue;
    Triangle t{{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}};  // CGAL: counter-clockwise
    std::rotate(t.n, std::min_element(t.n, t.n + 3), t.n + 3);
    if (keep(t.n[0])) triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end(), [](const Triangle& x, const Triangle& y) {
    return std::lexicographical_compare(x.n, x.n + 3, y.n, y.n + 3);
  });
  std::vector<NodeId> out;
  out.reserve(3 * triangles.size());
  for (const Triangle& t : triangles) out.insert(out.end(), t.n, t.n + 3);
  return out;
}

/// The constrained Delaunay triangles of `nodes` (ids into it) with the
/// boundary edges `edges` as constraints, those inside the domain (an odd
/// nesting level), each counter-clockwise from its lowest id, sorted: a
/// function of the node set and the edges alone.
std::vector<NodeId> constrained_delaunay_triangles(const std::vector<Vec2>& nodes,
                                                   const std::vector<std::array<Vec2, 2>>& edges) {
  std::vector<NodeId> all(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) all[k] = static_cast<NodeId>(k);
  ConstrainedDelaunay dt;
  triangulate_constrained(dt, nodes, all, boundary_edge_ids(nodes, edges));
  mark_nesting(dt);
  return inside_triangles(dt, [](NodeId) { return true; });
}

/// One strip of constrained_delaunay_triangles_by_strips: the triangulation
/// of the nodes `held` (whole ids, ascending) constrained by `constraints`;
/// into `out` (sorted, each counter-clockwise from its lowest id) its inside
/// faces whose lowest node is in [core_begin, core_end). False where a face
/// with a core node is not certified a face of the whole's: its circumcircle
/// reaches `below` or `above` (where nodes were left out) or the seed's ray
/// is not decided.
bool strip_triangles(const std::vector<Vec2>& nodes, const std::vector<NodeId>& held,
                     const std::vector<std::array<NodeId, 2>>& constraints, NodeId core_begin, NodeId core_end,
                     double below, double above, double spacing, std::vector<NodeId>& out) {
  ConstrainedDelaunay dt;
  triangulate_constrained(dt, nodes, held, constraints);

  const auto in_core = [&](NodeId n) { return n >= core_begin && n < core_end; };
  const auto touches_core = [&](ConstrainedDelaunay::Face_handle f) {
    return in_core(f->vertex(0)->info()) || in_core(f->vertex(1)->info()) || in_core(f->vertex(2)->info());
  };
  const auto corner = [](ConstrainedDelaunay::Face_handle f, int k) {
    return Vec2{f->vertex(k)->point().x(), f->vertex(k)->point().y()};
  };
  // The best-shaped face with a core node seeds the nesting parity.
  ConstrainedDelaunay::Face_handle seed;
  double seed_quality = 0.0;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (!touches_core(f)) continue;
    const Vec2 ab = corner(f, 1) - corner(f, 0), ac = corner(f, 2) - corner(f, 0), bc = corner(f, 2) - corner(f, 1);
    const double quality = std::abs(cross(ab, ac)) / (dot(ab, ab) + dot(ac, ac) + dot(bc, bc));
    if (quality > seed_quality) {
      seed_quality = quality;
      seed = f;
    }
  }
  if (seed == ConstrainedDelaunay::Face_handle()) return false;
  // The seed's parity: the boundary edges a ray from its centroid towards +x
  // crosses (half-open in y, so an end on the ray counts once), exactly.
  const auto orientation = dt.geom_traits().orientation_2_object();
  const Kernel::Point_2 p(
      (seed->vertex(0)->point().x() + seed->vertex(1)->point().x() + seed->vertex(2)->point().x()) / 3.0,
      (seed->vertex(0)->point().y() + seed->vertex(1)->point().y() + seed->vertex(2)->point().y()) / 3.0);
  for (int k = 0; k < 3; ++k)
    if (orientation(seed->vertex(k)->point(), seed->vertex((k + 1) % 3)->point(), p) != CGAL::LEFT_TURN) return false;
  int crossings = 0;
  for (const auto& c : constraints) {
    Kernel::Point_2 low(nodes[c[0]].x, nodes[c[0]].y), high(nodes[c[1]].x, nodes[c[1]].y);
    if (low.y() > high.y()) std::swap(low, high);
    if (!(low.y() <= p.y() && p.y() < high.y())) continue;
    const CGAL::Orientation side = orientation(low, high, p);
    if (side == CGAL::COLLINEAR) return false;
    crossings += side == CGAL::LEFT_TURN ? 1 : 0;
  }
  // Carried face to face, flipping across each constrained edge; a face
  // reached twice with two parities would mean the held boundary is not
  // closed where it matters: not certified.
  for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info().level = -1;
  seed->info().level = crossings % 2;
  std::vector<ConstrainedDelaunay::Face_handle> stack{seed};
  while (!stack.empty()) {
    const ConstrainedDelaunay::Face_handle f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      const ConstrainedDelaunay::Face_handle g = f->neighbor(i);
      if (dt.is_infinite(g)) continue;
      const int parity = f->info().level ^ (f->is_constrained(i) ? 1 : 0);
      if (g->info().level == -1) {
        g->info().level = parity;
        stack.push_back(g);
      } else if (g->info().level != parity) {
        return false;
      }
    }
  }
  // Certified: each inside face with a core node has a circumcircle of at
  // most 4 spacings (computed well) clear of the nodes left out. (Its
  // outside faces need not be: they may span a hole.)
  const double largest = 4.0 * spacing;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (f->info().level != 1 || !touches_core(f)) continue;
    const Vec2 a = corner(f, 0), ab = corner(f, 1) - a, ac = corner(f, 2) - a;
    const double d = 2.0 * cross(ab, ac);
    if (!(std::abs(d) > 0.0)) return false;
    const double ab2 = dot(ab, ab), ac2 = dot(ac, ac);
    const Vec2 centre = a + (1.0 / d) * Vec2{ac.y * ab2 - ab.y * ac2, ab.x * ac2 - ac.x * ab2};
    const double radius = norm(centre - a);
    const double slack = 1e-9 * spacing + 1e-12 * (std::abs(centre.y) + radius);
    if (!(radius < largest) || !(centre.y - radius - slack > below) || !(centre.y + radius + slack < above))
      return false;
  }
  out = inside_triangles(dt, in_core);
  return true;
}

/// The same triangles, found strip by strip of the row bands floor(y /
/// spacing) that sort_by_band orders `nodes` by, so that no more than a
/// strip's nodes are ever in CGAL's triangulation at once (a whole one takes
/// about 200 B a node, more than the lattice itself).
///
/// A strip's core is `strip_rows` rows; its triangulation is of the core,
/// `guard` rows on each side and the ends of every boundary edge near them,
/// constrained by those edges. A face of it whose circumcircle lies inside
/// the rows held (clear of every node left out) is a face of the whole's:
/// every node inside that circle is held and so is every boundary edge that
/// could hide one, so it is empty there as in the whole; and the faces round
/// a core node, all of them such faces, close its star, which is therefore
/// the whole's. Which faces are inside (the whole's nesting parity) is the
/// parity of the boundary edges a horizontal ray crosses from one well-shaped
/// face, with CGAL's exact orientation, carried to the others across the
/// constrained edges. A strip whose core faces are not all certified so (a
/// circumcircle wider than the guard) is done again with twice the guard,
/// up to the whole lattice, which is constrained_delaunay_triangles itself.
/// strip_rows 0: the whole at once; kAutomaticStripRows: whole below
/// kWholeDelaunayNodes (CGAL's peak a few tens of MB), else 16 strips or more.
std::vector<NodeId> constrained_delaunay_triangles_by_strips(const std::vector<Vec2>& nodes,
                                                             const std::vector<std::array<Vec2, 2>>& edges,
                                                             double spacing, std::size_t strip_rows) {
  if (strip_rows == 0 || nodes.empty() || (strip_rows == kAutomaticStripRows && nodes.size() < kWholeDelaunayNodes))
    return constrained_delaunay_triangles(nodes, edges);
  // The rows: runs of one band value, in id order.
  std::vector<NodeId> row_start{0};
  std::vector<double> row_band{std::floor(nodes[0].y / spacing)};
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    const double band = std::floor(nodes[k].y / spacing);
    if (band != row_band.back()) {
      row_start.push_back(static_cast<NodeId>(k));
      row_band.push_back(band);
    }
  }
  const std::size_t rows = row_band.size();
  row_start.push_back(static_cast<NodeId>(nodes.size()));
  // Automatic: 16 strips or more, of kLeastStripRows rows at least.
  if (strip_rows == kAutomaticStripRows) strip_rows = std::max(kLeastStripRows, rows / 16);
  if (rows <= strip_rows) return constrained_delaunay_triangles(nodes, edges);

  // The boundary edges by their ends' ids, with their extent in y.
  struct Edge {
    NodeId a, b;
    double y_low, y_high;
  };
  std::vector<Edge> boundary;
  boundary.reserve(edges.size());
  for (const auto& [a, b] : boundary_edge_ids(nodes, edges))
    boundary.push_back({a, b, std::min(nodes[a].y, nodes[b].y), std::max(nodes[a].y, nodes[b].y)});

  const double r = random_lattice_min_distance(spacing);
  constexpr std::size_t kFirstGuardRows = 8;
  std::vector<NodeId> out;
  out.reserve(6 * nodes.size());
  for (std::size_t core_first = 0; core_first < rows; core_first += strip_rows) {
    const std::size_t core_end = std::min(rows, core_first + strip_rows);
    for (std::size_t guard = kFirstGuardRows;; guard *= 2) {
      const std::size_t held_first = core_first > guard ? core_first - guard : 0;
      const std::size_t held_end = std::min(rows, core_end + guard);
      if (held_first == 0 && held_end == rows) {
        // The whole lattice: its own triangles, those of this core (and on).
        const std::vector<NodeId> all = constrained_delaunay_triangles(nodes, edges);
        for (std::size_t t = 0; t < all.size(); t += 3)
          if (all[t] >= row_start[core_first]) out.insert(out.end(), all.begin() + t, all.begin() + t + 3);
        return out;
      }
      // The nodes left out lie below `below` or above `above` (in y, with a
      // margin for the rounding of floor(y / spacing)).
      const double below =
          held_first == 0 ? -std::numeric_limits<double>::infinity() : (row_band[held_first] - 1e-6) * spacing;
      const double above =
          held_end == rows ? std::numeric_limits<double>::infinity() : (row_band[held_end] + 1e-6) * spacing;
      // Held: the rows, and the ends of the boundary edges within 4 r of them.
      std::vector<NodeId> held;
      std::vector<std::array<NodeId, 2>> constraints;
      for (NodeId n = row_start[held_first]; n < row_start[held_end]; ++n) held.push_back(n);
      const double reach_low = below - 4.0 * r, reach_high = above + 4.0 * r;
      for (const Edge& e : boundary) {
        if (e.y_high < reach_low || e.y_low > reach_high) continue;
        constraints.push_back({e.a, e.b});
        for (const NodeId n : {e.a, e.b})
          if (n < row_start[held_first] || n >= row_start[held_end]) held.push_back(n);
      }
      std::sort(held.begin(), held.end());
      held.erase(std::unique(held.begin(), held.end()), held.end());
      std::vector<NodeId> strip;
      if (strip_triangles(nodes, held, constraints, row_start[core_first], row_start[core_end], below, above, spacing,
                          strip)) {
        out.insert(out.end(), strip.begin(), strip.end());
        break;
      }
    }
  }
  return out;
}

/// Drops nodes that no triangle uses, keeping the others' order (so ids still
/// increase by band, and the triangles' canonical order holds). A safeguard:
/// every interior node is strictly inside and every boundary node on a
/// triangle's edge, so this finds none unless the boundary is degenerate.
void drop_unused_nodes(std::vector<Vec2>& nodes, std::vector<NodeId>& triangles) {
  constexpr NodeId kUnused = std::numeric_limits<NodeId>::max();
  std::vector<NodeId> renumbered(nodes.size(), kUnused);
  for (const NodeId n : triangles) renumbered[n] = 0;
  NodeId next = 0;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (renumbered[k] == kUnused) continue;
    renumbered[k] = next++;
    nodes[kept++] = nodes[k];
  }
  if (kept == nodes.size()) return;
  nodes.resize(kept);
  for (NodeId& n : triangles) n = renumbered[n];
}

/// The lattice from its boundary (nodes in seeding order, edges) and its
/// sampling region (the grid's box and the inside test).
template <class Inside>
Triangulation random_lattice(BoundaryChain chain, Vec2 lower_left, Vec2 upper_right, const Inside& inside,
                             double spacing, std::uint64_t seed, std::size_t strip_rows) {
  const double r = random_lattice_min_distance(spacing);
  std::vector<Vec2> nodes = std::move(chain.nodes);
  {
    DiscGrid grid(lower_left, upper_right, r);
    fill_poisson_disc(seed, r, grid, inside, nodes);
  }
  sort_by_band(nodes, spacing);
  std::vector<NodeId> triangles = constrained_delaunay_triangles_by_strips(nodes, chain.edges, spacing, strip_rows);
  drop_unused_nodes(nodes, triangles);
  return triangulation_from_triangles(std::move(nodes), std::move(triangles));
}

void check(const DomainBoundary& boundary, double spacing) {
  require_positive_length(spacing, "spacing");
  if (boundary.loops.empty()) throw std::invalid_argument("random lattice: the domain has no boundary loops");
  for (std::size_t l = 0; l < boundary.loops.size(); ++l) {
    const auto& loop = boundary.loops[l];
    if (loop.size() < 3)
      throw std::invalid_argument("random lattice: boundary loop " + std::to_string(l) + " has " +
                                  std::to_string(loop.size()) + " vertices; a loop needs at least 3");
    for (const Vec2 v : loop)
      if (!(std::isfinite(v.x) && std::isfinite(v.y)))
        throw std::invalid_argument("random lattice: boundary loop " + std::to_string(l) +
                                    " has a vertex that is not finite");
  }
  if (!(domain_area(boundary) > 0.0))
    throw std::invalid_argument(
        "random lattice: the boundary loops enclose no area (outer loops run counter-clockwise, holes clockwise)");
  const auto estimate = static_cast<double>(random_lattice_node_estimate(boundary, spacing));
  if (!(estimate <= kMaxNodes)) {
    throw std::invalid_argument("random lattice: spacing " + std::to_string(spacing) + " m gives about " +
                                std::to_string(estimate) + " nodes on a domain of " +
                                std::to_string(domain_area(boundary)) + " m^2; at most 2^30 are allowed (spacing >= " +
                                std::to_string(spacing * std::sqrt(estimate / kMaxNodes)) + " m)");
  }
  Vec2 lower_left = boundary.loops[0][0], upper_right = lower_left;
  for (const auto& loop : boundary.loops) {
    for (const Vec2 v : loop) {
      lower_left = {std::min(lower_left.x, v.x), std::min(lower_left.y, v.y)};
      upper_right = {std::max(upper_right.x, v.x), std::max(upper_right.y, v.y)};
    }
  }
  const Vec2 size = upper_right - lower_left;
  const double per_metre = 1.5 / random_lattice_min_distance(spacing);
  const double cells = (size.x * per_metre + 1.0) * (size.y * per_metre + 1.0);
  if (!(cells <= kMaxGridCells)) {
    throw std::invalid_argument("random lattice: the domain's bounding box, " + std::to_string(size.x) + " x " +
                                std::to_string(size.y) + " m, needs " + std::to_string(cells) +
                                " sampling cells at spacing " + std::to_string(spacing) +
                                " m; at most 2^32 are allowed");
  }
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

std::uint64_t random_lattice_node_estimate(const DomainBoundary& boundary, double spacing) {
  const double r = random_lattice_min_distance(spacing);
  const double nodes = kNodesPerMinDistanceSquared * domain_area(boundary) / (r * r) +
                       kNodesPerPerimeterOverMinDistance * domain_perimeter(boundary) / r;
  if (!(nodes < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();
  if (!(nodes > 0.0)) return 0;  // loops the wrong way round: no area
  return static_cast<std::uint64_t>(nodes);
}

Triangulation build_random_lattice(const RandomLatticeSpec& spec, std::size_t strip_rows) {
  check(spec);
  const double H = spec.length, B = spec.height;
  const double r = random_lattice_min_distance(spec.spacing);
  // The same nodes as the domain path would put on the rectangle, but seeded
  // side by side (bottom, top, left, right) as this lattice always was: its
  // bits stay those of earlier versions.
  DomainBoundary rectangle;
  rectangle.loops.push_back({{0.0, 0.0}, {H, 0.0}, {H, B}, {0.0, B}});
  BoundaryChain chain = boundary_chain(rectangle, spec.spacing, r);
  chain.nodes = boundary_nodes(spec, r);
  const auto inside = [H, B](Vec2 q) { return q.x > 0.0 && q.x < H && q.y > 0.0 && q.y < B; };
  return random_lattice(std::move(chain), {0.0, 0.0}, {H, B}, inside, spec.spacing, spec.seed, strip_rows);
}

Triangulation build_random_lattice(const DomainBoundary& boundary, double spacing, std::uint64_t seed,
                                   std::size_t strip_rows) {
  check(boundary, spacing);
  const double r = random_lattice_min_distance(spacing);
  const DomainLocator locator(boundary);
  const double clearance = kBoundaryClearance * r;
  const auto inside = [&](Vec2 q) { return locator.locate(q, clearance) == DomainLocator::Where::inside; };
  return random_lattice(boundary_chain(boundary, spacing, r), locator.lower_left(), locator.upper_right(), inside,
                        spacing, seed, strip_rows);
}

}  // namespace latdem
