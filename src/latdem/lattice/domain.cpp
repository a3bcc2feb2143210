#include "latdem/lattice/domain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

// CGAL only here, never in a header (as in random_lattice.cpp, whose comment
// says why the pragmas are there).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/convex_hull_2.h>
#pragma GCC diagnostic pop

#include "latdem/core/portable_trig.hpp"

namespace latdem {
namespace {

// Exact constructions: the Boolean operations create vertices where edges
// cross (a hole's polygon through a side), and deciding afterwards whether
// those lie on one line or whether a cut removed anything must not depend on
// rounding.
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPoint = Exact::Point_2;
using ExactPolygon = CGAL::Polygon_2<Exact>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<Exact>;
using ExactPolygonSet = CGAL::Polygon_set_2<Exact>;

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMinDiscSides = 12;
constexpr double kMaxDiscSides = 16777216.0;  // 2^24

// ---------------------------------------------------------------------------
// Primitives as exact polygons, each checked first.

[[noreturn]] void refuse(const std::string& name, const std::string& rule) {
  throw std::invalid_argument(name + ": " + rule);
}

// CGAL's exact kernel decides first in interval arithmetic, which is sound
// only while its products of coordinates (up to the fifth degree, comparing
// where edges cross) do not overflow: a triangle of 1e150 m already trips
// its assertions (tests/fuzz/regressions), and would get wrong answers
// without them.
constexpr double kMaxCoordinate = 1e50;

void require_finite(Vec2 value, const std::string& name, const std::string& field) {
  if (!(std::isfinite(value.x) && std::isfinite(value.y)))
    refuse(name, fmt::format("{} must be finite, got ({}, {})", field, value.x, value.y));
  if (!(std::abs(value.x) <= kMaxCoordinate && std::abs(value.y) <= kMaxCoordinate))
    refuse(name, fmt::format("{} must lie within 1e50 m of the origin, got ({}, {})", field, value.x, value.y));
}

void require_positive(double value, const std::string& name, const char* field) {
  if (!(std::isfinite(value) && value > 0.0))
    refuse(name, fmt::format("{} must be finite and > 0 m, got {}", field, value));
  if (!(value <= kMaxCoordinate)) refuse(name, fmt::format("{} must be at most 1e50 m, got {}", field, value));
}

/// Whether a simple polygon runs counter-clockwise: the turn at its
/// lowest-leftmost vertex, one exact predicate. (Its lazy exact area would be
/// a sum of as many terms as sides, whose expression tree a disc of 10^5
/// sides overflows the stack to destroy.)
bool is_counter_clockwise(const ExactPolygon& polygon) {
  const auto lowest = polygon.left_vertex();  // lexicographically smallest: exact comparisons
  const auto before = lowest == polygon.vertices_begin() ? std::prev(polygon.vertices_end()) : std::prev(lowest);
  const auto after = std::next(lowest) == polygon.vertices_end() ? polygon.vertices_begin() : std::next(lowest);
  return CGAL::orientation(*before, *lowest, *after) == CGAL::COUNTERCLOCKWISE;
}

/// A disc part's centre and radius checked, and the sides of its polygon at
/// the spacing (refused, naming the part, where there would be too many).
std::size_t checked_disc_sides(const DomainPrimitive& part, const std::string& name, double spacing) {
  require_finite(part.centre, name, "centre");
  require_positive(part.radius, name, "disc radius");
  try {
    return disc_polygon_sides(part.radius, spacing);
  } catch (const std::invalid_argument& e) {
    refuse(name, e.what());
  }
}

/// A simple polygon of non-zero area, counter-clockwise (what Polygon_set_2 takes).
ExactPolygon counter_clockwise(const std::vector<Vec2>& vertices) {
  ExactPolygon polygon;
  for (const Vec2 v : vertices) polygon.push_back(ExactPoint(v.x, v.y));
  if (!is_counter_clockwise(polygon)) polygon.reverse_orientation();
  return polygon;
}

ExactPolygon polygon_of(const DomainPrimitive& part, const std::string& name, double spacing) {
  switch (part.kind) {
    case DomainPrimitive::Kind::polygon: {
      if (part.vertices.size() < 3)
        refuse(name, fmt::format("a polygon needs at least 3 vertices, got {}", part.vertices.size()));
      for (std::size_t k = 0; k < part.vertices.size(); ++k)
        require_finite(part.vertices[k], name, fmt::format("vertices[{}]", k));
      ExactPolygon polygon;
      for (const Vec2 v : part.vertices) polygon.push_back(ExactPoint(v.x, v.y));
      // Exact predicates: a polygon that only just touches itself is refused too.
      if (!polygon.is_simple())
        refuse(name, "the polygon is not simple: two of its edges cross or touch, or a vertex repeats");
      if (polygon.area() == 0) refuse(name, "the polygon has zero area");
      if (polygon.area() < 0) polygon.reverse_orientation();
      return polygon;
    }
    case DomainPrimitive::Kind::rectangle: {
      require_finite(part.min, name, "min");
      require_finite(part.max, name, "max");
      if (!(part.min.x < part.max.x && part.min.y < part.max.y))
        refuse(name,
               fmt::format("a rectangle's min must be below its max in x and in y, got min ({}, {}), max ({}, {})",
                           part.min.x, part.min.y, part.max.x, part.max.y));
      return counter_clockwise({part.min, {part.max.x, part.min.y}, part.max, {part.min.x, part.max.y}});
    }
    case DomainPrimitive::Kind::disc: {
      const std::size_t sides = checked_disc_sides(part, name, spacing);
      return counter_clockwise(disc_polygon(part.centre, part.radius, sides));
    }
    case DomainPrimitive::Kind::notch: {
      require_finite(part.from, name, "from");
      require_finite(part.to, name, "to");
      require_positive(part.width, name, "notch width");
      const Vec2 d = part.to - part.from;
      if (d.x == 0.0 && d.y == 0.0) refuse(name, "the notch has zero length: from and to are the same point");
      // The unit normal by division, component by component: along an axis it
      // is exactly (+-1, 0) or (0, +-1), so an axis-aligned notch has exactly
      // the corners from +- width / 2 (sqrt(h * h) == |h| in IEEE arithmetic).
      const double length = norm(d);
      const Vec2 half_width = (0.5 * part.width) * Vec2{-d.y / length, d.x / length};
      return counter_clockwise(
          {part.from - half_width, part.to - half_width, part.to + half_width, part.from + half_width});
    }
  }
  refuse(name, "unknown kind of part");
}

/// A part's bounding box, grown into [lo, hi]: it holds the part's polygon.
void grow_bounds(const DomainPrimitive& part, Vec2& lo, Vec2& hi) {
  const auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  switch (part.kind) {
    case DomainPrimitive::Kind::polygon:
      for (const Vec2 v : part.vertices) grow(v);
      break;
    case DomainPrimitive::Kind::rectangle:
      grow(part.min);
      grow(part.max);
      break;
    case DomainPrimitive::Kind::disc:  // its polygon is inscribed in the circle
      grow(part.centre - Vec2{part.radius, part.radius});
      grow(part.centre + Vec2{part.radius, part.radius});
      break;
    case DomainPrimitive::Kind::notch:  // the rectangle of its width about from -> to
      for (const Vec2 end : {part.from, part.to}) {
        grow(end - Vec2{part.width, part.width});
        grow(end + Vec2{part.width, part.width});
      }
      break;
  }
}

/// A disc cut from a domain that lies in the box [lo, hi] (every part added
/// so far does). Of the disc's polygon P only P ∩ box matters, and a disc far
/// larger than the domain (a gently curved edge, or a fuzzed radius) has up to
/// 2^24 sides, which CGAL's exact Boolean operations take about 1.6 kB and
/// 10 us each to cut: 27 GB for 2^24. Returns P' = the convex hull of P's
/// vertices within 2 L of the box and of the box's corners inside P. P' ⊆ P
/// (P is convex), and P' holds every vertex of P ∩ box (P's vertices in the
/// box, the box's corners in P, and where P's edges, at most L long, cross
/// the box: between two hull points), so P' ∩ box = P ∩ box: the cut leaves
/// the same domain, bitwise, at the cost of the disc's sides near the domain.
/// (P as rounded to doubles is convex, which is checked: its vertices near
/// the box must all be corners of their hull.) Throws as polygon_of does,
/// and for a P' without area (P does not reach into the box: the cut removes
/// nothing).
ExactPolygon cut_disc_polygon(const DomainPrimitive& part, const std::string& name, double spacing, Vec2 lo, Vec2 hi) {
  const std::size_t sides = checked_disc_sides(part, name, spacing);
  const auto vertex = [&](std::size_t k) {  // disc_polygon's vertex k
    const CosSin cs = cos_sin_of_turn_fraction(k % sides, sides);
    return Vec2{part.centre.x + part.radius * cs.c, part.centre.y + part.radius * cs.s};
  };
  const double margin = 2.0 * spacing;
  std::vector<ExactPoint> points;
  for (std::size_t k = 0; k < sides; ++k) {
    const Vec2 v = vertex(k);
    if (v.x >= lo.x - margin && v.x <= hi.x + margin && v.y >= lo.y - margin && v.y <= hi.y + margin)
      points.emplace_back(v.x, v.y);
  }
  std::vector<ExactPoint> hull;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  // Rounded to doubles the polygon is convex while the rounding (an ulp of the
  // centre's coordinates) stays below its sagitta; where it does not (a disc
  // of millions of sides far from the origin), the whole polygon, as before.
  if (hull.size() != points.size()) return counter_clockwise(disc_polygon(part.centre, part.radius, sides));
  const ExactPoint centre(part.centre.x, part.centre.y);
  for (const Vec2 corner : {lo, Vec2{hi.x, lo.y}, hi, Vec2{lo.x, hi.y}}) {
    // In P when in one of its fan triangles (centre, v_k, v_k+1): the one at
    // the corner's angle, give or take two (atan2 rounds far below the
    // 2 pi / 2^24 a triangle spans).
    const double turn = std::atan2(corner.y - part.centre.y, corner.x - part.centre.x) / (2.0 * kPi);
    const auto k0 = static_cast<std::size_t>(std::floor((turn < 0.0 ? turn + 1.0 : turn) * static_cast<double>(sides)));
    const ExactPoint c(corner.x, corner.y);
    bool inside = false;
    for (std::size_t k = k0 + sides - 2; !inside && k <= k0 + sides + 2; ++k) {
      const Vec2 a = vertex(k), b = vertex(k + 1);
      const ExactPoint pa(a.x, a.y), pb(b.x, b.y);
      inside = CGAL::orientation(centre, pa, c) != CGAL::CLOCKWISE && CGAL::orientation(pa, pb, c) != CGAL::CLOCKWISE &&
               CGAL::orientation(pb, centre, c) != CGAL::CLOCKWISE;
    }
    if (inside) points.push_back(c);
  }
  hull.clear();
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));  // counter-clockwise
  if (hull.size() < 3) throw std::invalid_argument(name + " (cut) lies outside the domain: it removes nothing");
  return ExactPolygon(hull.begin(), hull.end());
}

// ---------------------------------------------------------------------------
// Back to doubles.

bool lower(Vec2 a, Vec2 b) {
  return a.y != b.y ? a.y < b.y : a.x < b.x;
}

double signed_area(const std::vector<Vec2>& loop) {
  double twice = 0.0;
  for (std::size_t k = 1; k + 1 < loop.size(); ++k) twice += cross(loop[k] - loop[0], loop[k + 1] - loop[0]);
  return 0.5 * twice;
}

/// A loop of the exact result as doubles: oriented counter-clockwise for an
/// outer boundary (orientation +1), clockwise for a hole (-1); without the
/// vertices where it goes straight on (the Boolean operations leave one
/// wherever an input edge was split, and a lattice node there would be
/// pointless); starting at its lowest vertex.
std::vector<Vec2> loop_of(ExactPolygon polygon, int orientation) {
  if (is_counter_clockwise(polygon) != (orientation > 0)) polygon.reverse_orientation();
  std::vector<ExactPoint> points(polygon.vertices_begin(), polygon.vertices_end());
  for (bool dropped = true; dropped && points.size() > 3;) {
    dropped = false;
    for (std::size_t k = 0; k < points.size() && points.size() > 3; ++k) {
      const ExactPoint& before = points[(k + points.size() - 1) % points.size()];
      const ExactPoint& after = points[(k + 1) % points.size()];
      if (CGAL::orientation(before, points[k], after) == CGAL::COLLINEAR) {
        points.erase(points.begin() + static_cast<std::ptrdiff_t>(k));
        dropped = true;
      }
    }
  }
  std::vector<Vec2> loop;
  loop.reserve(points.size());
  for (const ExactPoint& p : points) {
    // exact(): the exact coordinate rounded by GMP, the same on every
    // machine, whatever interval the lazy number happens to hold by then.
    // Input vertices (doubles) come back unchanged.
    const Vec2 v{CGAL::to_double(CGAL::exact(p.x())), CGAL::to_double(CGAL::exact(p.y()))};
    if (loop.empty() || v.x != loop.back().x || v.y != loop.back().y) loop.push_back(v);
  }
  while (loop.size() > 1 && loop.back().x == loop.front().x && loop.back().y == loop.front().y) loop.pop_back();
  if (loop.size() < 3 || (signed_area(loop) > 0.0) != (orientation > 0)) {
    const Vec2 at = loop.empty() ? Vec2{} : loop.front();
    throw std::invalid_argument(
        fmt::format("domain: near ({}, {}) a piece of the domain or of a hole is too thin to keep its shape in double "
                    "precision; make it wider",
                    at.x, at.y));
  }
  std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end(), lower), loop.end());
  return loop;
}

double distance_squared_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a, d = p - a;
  const double e2 = dot(e, e);
  const double t = e2 > 0.0 ? std::clamp(dot(d, e) / e2, 0.0, 1.0) : 0.0;
  const Vec2 off = p - (a + t * e);
  return dot(off, off);
}

}  // namespace

std::size_t disc_polygon_sides(double radius, double spacing) {
  if (!(std::isfinite(radius) && radius > 0.0 && std::isfinite(spacing) && spacing > 0.0))
    throw std::invalid_argument(
        fmt::format("disc: radius and spacing must be finite and > 0 m, got {} and {}", radius, spacing));
  const double sides = std::ceil(2.0 * kPi * radius / spacing);
  if (!(sides <= kMaxDiscSides))
    throw std::invalid_argument(fmt::format(
        "disc: radius {} m over spacing {} m needs {} sides; at most 2^24 are allowed", radius, spacing, sides));
  // A multiple of 4 puts vertices (nodes) exactly at the disc's poles and
  // sides, where a Brazilian disc is loaded and a hole's stress peaks.
  const std::size_t n = std::max(kMinDiscSides, static_cast<std::size_t>(sides));
  return (n + 3) / 4 * 4;
}

std::vector<Vec2> disc_polygon(Vec2 centre, double radius, std::size_t sides) {
  std::vector<Vec2> vertices;
  vertices.reserve(sides);
  for (std::size_t k = 0; k < sides; ++k) {
    const CosSin cs = cos_sin_of_turn_fraction(k, sides);
    vertices.push_back({centre.x + radius * cs.c, centre.y + radius * cs.s});
  }
  return vertices;
}

DomainBoundary domain_boundary(const Domain& domain, double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0.0))
    throw std::invalid_argument(fmt::format("domain: spacing must be finite and > 0 m, got {}", spacing));
  if (domain.parts.empty()) throw std::invalid_argument("domain: it has no parts; the first part must add to it");

  ExactPolygonSet set;
  // The bounding box of the parts added so far: it holds the domain.
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -1.0 * lo;
  for (std::size_t k = 0; k < domain.parts.size(); ++k) {
    const DomainPrimitive& part = domain.parts[k];
    const std::string name = part.name.empty() ? fmt::format("domain.parts[{}]", k) : part.name;
    const ExactPolygon polygon = k > 0 && part.cut && part.kind == DomainPrimitive::Kind::disc
                                     ? cut_disc_polygon(part, name, spacing, lo, hi)
                                     : polygon_of(part, name, spacing);
    if (!part.cut) grow_bounds(part, lo, hi);
    if (k == 0) {
      if (part.cut)
        refuse(name, "the first part must add to the domain (cut = false): there is nothing to cut from yet");
      set = ExactPolygonSet(polygon);
    } else if (part.cut) {
      // Regularised: a cut that only touches the domain's boundary removes nothing.
      if (!set.do_intersect(polygon))
        throw std::invalid_argument(name + " (cut) lies outside the domain: it removes nothing");
      set.difference(polygon);
      if (set.is_empty()) throw std::invalid_argument(name + " (cut) leaves nothing: the domain is empty");
    } else {
      // A part apart from the rest is allowed: the domain may have several pieces.
      set.join(polygon);
    }
  }

  std::vector<ExactPolygonWithHoles> pieces;
  set.polygons_with_holes(std::back_inserter(pieces));
  std::vector<std::vector<std::vector<Vec2>>> piece_loops;  // per piece: outer, then holes
  for (const ExactPolygonWithHoles& piece : pieces) {
    std::vector<std::vector<Vec2>> loops{loop_of(piece.outer_boundary(), +1)};
    for (auto hole = piece.holes_begin(); hole != piece.holes_end(); ++hole) loops.push_back(loop_of(*hole, -1));
    std::sort(loops.begin() + 1, loops.end(),
              [](const std::vector<Vec2>& a, const std::vector<Vec2>& b) { return lower(a.front(), b.front()); });
    piece_loops.push_back(std::move(loops));
  }
  // An order of CGAL's own (its arrangement's) would tie the lattice to the
  // CGAL version; the lowest vertices give one of the shape alone.
  std::sort(piece_loops.begin(), piece_loops.end(),
            [](const auto& a, const auto& b) { return lower(a.front().front(), b.front().front()); });
  DomainBoundary boundary;
  for (auto& loops : piece_loops)
    for (auto& loop : loops) boundary.loops.push_back(std::move(loop));
  return boundary;
}

DomainLocator::DomainLocator(const DomainBoundary& boundary) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  lower_left_ = {inf, inf};
  upper_right_ = {-inf, -inf};
  for (const auto& loop : boundary.loops) {
    for (std::size_t k = 0; k < loop.size(); ++k) {
      edges_.push_back({loop[k], loop[(k + 1) % loop.size()]});
      lower_left_ = {std::min(lower_left_.x, loop[k].x), std::min(lower_left_.y, loop[k].y)};
      upper_right_ = {std::max(upper_right_.x, loop[k].x), std::max(upper_right_.y, loop[k].y)};
    }
  }
  // As many slabs as edges: a slab of a convex loop then holds about two.
  const std::size_t slabs = std::max<std::size_t>(1, edges_.size());
  const double height = upper_right_.y - lower_left_.y;
  slabs_per_metre_ = height > 0.0 ? static_cast<double>(slabs) / height : 0.0;
  slab_begin_.assign(slabs + 1, 0);
  for (const Edge& e : edges_)
    for (std::size_t s = slab_of(std::min(e.a.y, e.b.y)); s <= slab_of(std::max(e.a.y, e.b.y)); ++s)
      ++slab_begin_[s + 1];
  for (std::size_t s = 0; s < slabs; ++s) slab_begin_[s + 1] += slab_begin_[s];
  slab_edge_.resize(slab_begin_[slabs]);
  std::vector<std::size_t> fill(slab_begin_.begin(), slab_begin_.end() - 1);
  for (std::size_t k = 0; k < edges_.size(); ++k)
    for (std::size_t s = slab_of(std::min(edges_[k].a.y, edges_[k].b.y));
         s <= slab_of(std::max(edges_[k].a.y, edges_[k].b.y)); ++s)
      slab_edge_[fill[s]++] = k;
}

// Monotone in y (every step is), which is all the crossing count needs: an
// edge whose y-range holds p.y is listed in p.y's slab.
std::size_t DomainLocator::slab_of(double y) const {
  const double t = (y - lower_left_.y) * slabs_per_metre_;
  const std::size_t last = slab_begin_.size() - 2;
  if (!(t > 0.0)) return 0;
  if (!(t < static_cast<double>(last))) return last;
  return static_cast<std::size_t>(t);
}

DomainLocator::Where DomainLocator::locate(Vec2 p, double tolerance) const {
  if (!(p.x >= lower_left_.x - tolerance && p.x <= upper_right_.x + tolerance && p.y >= lower_left_.y - tolerance &&
        p.y <= upper_right_.y + tolerance))
    return Where::outside;
  const double tolerance2 = tolerance * tolerance;
  for (std::size_t s = slab_of(p.y - tolerance), last = slab_of(p.y + tolerance); s <= last; ++s)
    for (std::size_t k = slab_begin_[s]; k < slab_begin_[s + 1]; ++k) {
      const Edge& e = edges_[slab_edge_[k]];
      if (distance_squared_to_segment(p, e.a, e.b) <= tolerance2) return Where::on_boundary;
    }
  bool inside = false;
  const std::size_t s = slab_of(p.y);
  for (std::size_t k = slab_begin_[s]; k < slab_begin_[s + 1]; ++k) {
    const Edge& e = edges_[slab_edge_[k]];
    // Half-open in y, so a ray through a vertex counts the two edges there once.
    if ((e.a.y > p.y) != (e.b.y > p.y)) {
      const double x = e.a.x + (p.y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside ? Where::inside : Where::outside;
}

bool domain_contains(const DomainBoundary& boundary, Vec2 p) {
  const DomainLocator locator(boundary);
  const Vec2 size = locator.upper_right() - locator.lower_left();
  return locator.locate(p, 1e-12 * std::max(size.x, size.y)) != DomainLocator::Where::outside;
}

double domain_area(const DomainBoundary& boundary) {
  double area = 0.0;
  for (const auto& loop : boundary.loops) area += signed_area(loop);
  return area;
}

double domain_perimeter(const DomainBoundary& boundary) {
  double perimeter = 0.0;
  for (const auto& loop : boundary.loops)
    for (std::size_t k = 0; k < loop.size(); ++k) perimeter += norm(loop[(k + 1) % loop.size()] - loop[k]);
  return perimeter;
}

}  // namespace latdem
