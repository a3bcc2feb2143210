#pragma once
// A 2D specimen's shape: primitives (polygon, rectangle, disc, thin notch)
// added to or cut from one another in the order given. The random lattice
// (random_lattice.hpp) covers any domain; node sets and loads find its
// boundary through it.
#include <cstddef>
#include <string>
#include <vector>

#include "latdem/core/vec2.hpp"

namespace latdem {

struct DomainPrimitive {
  enum class Kind { polygon, rectangle, disc, notch };
  Kind kind = Kind::polygon;
  bool cut = false;            ///< false: added to the domain; true: cut out of it
  std::vector<Vec2> vertices;  ///< polygon: its vertices in order (either orientation), m
  Vec2 min, max;               ///< rectangle: corners, m
  Vec2 centre;                 ///< disc, m
  double radius = 0.0;         ///< disc, m
  Vec2 from, to;               ///< notch: the segment along its middle, m
  double width = 0.0;          ///< notch: its width, m (a rectangle around the segment)
  std::string name;            ///< for messages: "domain.parts[2]"
};

/// The primitives in order: the first must add; each later one adds to or
/// cuts from the union so far.
struct Domain {
  std::vector<DomainPrimitive> parts;
};

/// The domain as closed polygons at the resolution of a lattice of spacing
/// L: a disc becomes a regular polygon with sides of about L, the rest are
/// exact. Each loop counter-clockwise for an outer boundary and clockwise
/// for a hole, so the domain lies to the left of every boundary edge.
struct DomainBoundary {
  std::vector<std::vector<Vec2>> loops;
};

/// Sides of the regular polygon that stands for a disc of radius R on a
/// lattice of spacing L: n = max(12, ceil(2 pi R / L)) rounded up to a
/// multiple of 4 (vertices at the poles and sides), so each side is at most L
/// long and even a small hole stays round to the eye. Throws
/// std::invalid_argument for an R or L that is not finite and positive, or
/// when n would exceed 2^24 (R / L above 2.6e6).
std::size_t disc_polygon_sides(double radius, double spacing);

/// The regular n-gon inscribed in the circle (centre, R): vertex k at angle
/// 2 pi k / n, counter-clockwise from (cx + R, cy). Its cosines and sines come
/// from Taylor series with IEEE +, -, * and / only (domain.cpp), never from libm,
/// so the vertices are bitwise the same on every machine; they lie within a
/// few units in the last place of the circle. Its area is
/// (n / 2) R^2 sin(2 pi / n), short of pi R^2 by a fraction of at most
/// (2 pi / n)^2 / 6: 4.5 % at n = 12, 1.6e-4 at n = 200.
std::vector<Vec2> disc_polygon(Vec2 centre, double radius, std::size_t sides);

/// The boundary of the domain at the resolution of a lattice of spacing L:
/// the primitives as polygons (a disc as disc_polygon with
/// disc_polygon_sides(R, L) sides, a notch as the rectangle of its width
/// around its segment, ending at its ends), joined and cut in order in exact
/// arithmetic (CGAL's regularized Boolean operations), then rounded to
/// doubles. Vertices where the boundary goes straight on are dropped; every
/// corner is kept. Each loop starts at its lowest vertex (least y, then least
/// x); the pieces come in the order of their lowest vertices, each outer loop
/// followed by its holes. The domain may fall apart into several pieces (a
/// cut across it): that is allowed, each piece gets its own loops.
///
/// Throws std::invalid_argument naming the part (its `name`) and the rule: no
/// parts; a number that is not finite; a polygon with fewer than 3 vertices,
/// one that is not simple (edges that cross or touch, a repeated vertex) or
/// of zero area; a rectangle whose min is not below its max in x and in y; a
/// disc radius or notch width <= 0; a notch of zero length; a first part that
/// cuts; a cut that removes nothing ("lies outside the domain"); a cut that
/// leaves nothing ("the domain is empty"); a spacing that is not finite and
/// positive.
DomainBoundary domain_boundary(const Domain& domain, double spacing);

/// Point location in a boundary's loops, fast enough to ask for every
/// candidate node of a lattice: the edges are bucketed into horizontal slabs,
/// so a query reads the few edges that reach its y. Inside means an odd
/// number of loop edges crossed by the ray from p towards +x (the even-odd
/// rule; for non-crossing loops oriented as DomainBoundary says, the same as
/// the winding rule).
class DomainLocator {
 public:
  enum class Where { outside, on_boundary, inside };

  explicit DomainLocator(const DomainBoundary& boundary);

  /// On the boundary within `tolerance` (m) of an edge, else inside or outside.
  [[nodiscard]] Where locate(Vec2 p, double tolerance) const;

  [[nodiscard]] Vec2 lower_left() const { return lower_left_; }
  [[nodiscard]] Vec2 upper_right() const { return upper_right_; }

 private:
  struct Edge {
    Vec2 a, b;
  };
  [[nodiscard]] std::size_t slab_of(double y) const;

  std::vector<Edge> edges_;
  std::vector<std::size_t> slab_begin_;  ///< slab s holds slab_edge_[slab_begin_[s] .. slab_begin_[s + 1])
  std::vector<std::size_t> slab_edge_;
  Vec2 lower_left_, upper_right_;
  double slabs_per_metre_ = 0.0;
};

/// Whether p is in the domain; points on the boundary (within 1e-12 of the
/// larger side of the loops' bounding box) count as inside. Builds a
/// DomainLocator per call: for many points, build one and ask it.
bool domain_contains(const DomainBoundary& boundary, Vec2 p);

/// The area of the loops' polygons (holes subtracted), m^2.
double domain_area(const DomainBoundary& boundary);

/// The total length of the loops, holes included, m.
double domain_perimeter(const DomainBoundary& boundary);

}  // namespace latdem
