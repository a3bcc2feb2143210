// The seeded random lattice: a Poisson-disc sample over a rectangle, nodes
// exactly on its sides, and its Delaunay triangulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/lattice/random_lattice.hpp"
#include "support/domain_parts.hpp"

using namespace latdem;

namespace {

// About 2000 nodes: milliseconds to build.
constexpr RandomLatticeSpec kPlate{0.4, 0.1, 0.005, 7};

std::array<Vec2, 3> corners(const Triangulation& t, std::size_t k) {
  return {t.position[t.triangle_nodes[3 * k]], t.position[t.triangle_nodes[3 * k + 1]],
          t.position[t.triangle_nodes[3 * k + 2]]};
}

double circumradius(const std::array<Vec2, 3>& v) {
  const double a = norm(v[1] - v[0]), b = norm(v[2] - v[1]), c = norm(v[0] - v[2]);
  return a * b * c / (2.0 * cross(v[1] - v[0], v[2] - v[0]));
}

/// The incircle determinant of p against the counter-clockwise triangle v:
/// > 0 when p is strictly inside its circumcircle, in units of length^4.
double incircle(const std::array<Vec2, 3>& v, Vec2 p) {
  const Vec2 a = v[0] - p, b = v[1] - p, c = v[2] - p;
  return dot(a, a) * cross(b, c) + dot(b, b) * cross(c, a) + dot(c, c) * cross(a, b);
}

bool on_side(Vec2 p, const RandomLatticeSpec& s) {
  return p.x == 0.0 || p.x == s.length || p.y == 0.0 || p.y == s.height;
}

/// The two triangles of each interior edge, from the triangles' edge lists.
std::vector<std::array<std::uint32_t, 2>> triangles_of_springs(const Triangulation& t) {
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::array<std::uint32_t, 2>> out(t.spring_count(), {kNone, kNone});
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    for (int e = 0; e < 3; ++e) {
      auto& pair = out[t.triangle_springs[3 * k + e]];
      pair[pair[0] == kNone ? 0 : 1] = static_cast<std::uint32_t>(k);
    }
  }
  return out;
}

NodeId opposite_node(const Triangulation& t, std::size_t triangle, SpringId s) {
  for (int c = 0; c < 3; ++c) {
    const NodeId n = t.triangle_nodes[3 * triangle + c];
    if (n != t.spring_i[s] && n != t.spring_j[s]) return n;
  }
  return t.triangle_nodes[3 * triangle];
}

std::string message_of(const RandomLatticeSpec& spec) {
  try {
    (void)build_random_lattice(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(RandomLattice, TheSameSeedGivesBitwiseTheSameLatticeAndAnotherSeedAnotherOne) {
  const Triangulation a = build_random_lattice(kPlate);
  const Triangulation b = build_random_lattice(kPlate);
  ASSERT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), a.node_count() * sizeof(Vec2)), 0);
  EXPECT_EQ(a.triangle_nodes, b.triangle_nodes);
  EXPECT_EQ(a.spring_i, b.spring_i);
  EXPECT_EQ(a.spring_j, b.spring_j);

  RandomLatticeSpec other = kPlate;
  other.seed = 8;
  const Triangulation c = build_random_lattice(other);
  const bool same_nodes = c.node_count() == a.node_count() &&
                          std::memcmp(a.position.data(), c.position.data(), a.node_count() * sizeof(Vec2)) == 0;
  EXPECT_FALSE(same_nodes);
}

TEST(RandomLattice, TrianglesAreListedFromTheirLowestNodeInSortedOrder) {
  // CGAL's face order follows its insertion order; the lattice's must not.
  const Triangulation t = build_random_lattice(kPlate);
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    const NodeId* v = &t.triangle_nodes[3 * k];
    EXPECT_LT(v[0], v[1]);
    EXPECT_LT(v[0], v[2]);
    if (k > 0) EXPECT_TRUE(std::lexicographical_compare(v - 3, v, v, v + 3));
  }
}

TEST(RandomLattice, NoTwoNodesAreCloserThanTheMinimumDistance) {
  // Each node's nearest neighbour is joined to it by a Delaunay edge, so the
  // shortest edge is the shortest distance between any two nodes.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    RandomLatticeSpec spec = kPlate;
    spec.seed = seed;
    const Triangulation t = build_random_lattice(spec);
    const double r = random_lattice_min_distance(spec.spacing);
    double shortest2 = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < t.spring_count(); ++e) {
      const Vec2 d = t.position[t.spring_j[e]] - t.position[t.spring_i[e]];
      shortest2 = std::min(shortest2, dot(d, d));
    }
    EXPECT_GE(shortest2, r * r) << "seed " << seed;
  }
}

TEST(RandomLattice, TheSampleLeavesNoEmptyDiscOfTwiceTheMinimumDistance) {
  // Bridson's sampling stops around a node after 30 failed candidates in its
  // annulus r..2r: a hole that would take a disc of radius 2r is then missed
  // with negligible probability. A Delaunay circumcircle is an empty disc, so
  // every circumradius is below 2r, for triangles on the boundary too (their
  // circumcentre may lie outside the rectangle: the boundary nodes, r to 2r
  // apart, seed the sampling and fill the layer along the sides). Measured:
  // the largest circumradius is 1.1 to 1.3 r, but about 10 % of the triangles
  // exceed r, so the sample is not maximal in the strict sense (that would be
  // every interior circumradius < r).
  for (const RandomLatticeSpec& spec :
       {kPlate, RandomLatticeSpec{0.3, 0.05, 0.004, 3}, RandomLatticeSpec{1.0, 1.0, 0.02, 11}}) {
    const Triangulation t = build_random_lattice(spec);
    const double r = random_lattice_min_distance(spec.spacing);
    double largest = 0.0;
    for (std::size_t k = 0; k < t.triangle_count(); ++k) largest = std::max(largest, circumradius(corners(t, k)));
    EXPECT_LT(largest, 2.0 * r) << "seed " << spec.seed;
    EXPECT_GT(largest, r) << "seed " << spec.seed;  // the bound is not vacuous
  }
}

TEST(RandomLattice, NoNodeIsInsideTheCircumcircleOfANeighbouringTriangle) {
  // Locally Delaunay across every interior edge implies Delaunay: the opposite
  // node of the triangle across each edge is not strictly inside the circle.
  const Triangulation t = build_random_lattice(kPlate);
  const double tolerance = 1e-9 * std::pow(kPlate.spacing, 4);
  const auto sides = triangles_of_springs(t);
  std::size_t interior_edges = 0;
  for (SpringId s = 0; s < t.spring_count(); ++s) {
    if (t.spring_triangles[s] != 2) continue;
    ++interior_edges;
    for (int k = 0; k < 2; ++k) {
      const std::size_t here = sides[s][k], there = sides[s][1 - k];
      EXPECT_LE(incircle(corners(t, here), t.position[opposite_node(t, there, s)]), tolerance) << "edge " << s;
    }
  }
  EXPECT_GT(interior_edges, t.spring_count() / 2);
}

TEST(RandomLattice, NoNodeIsInsideAnyCircumcircleBruteForce) {
  const RandomLatticeSpec spec{0.1, 0.06, 0.01, 5};  // about 80 nodes
  const Triangulation t = build_random_lattice(spec);
  const double tolerance = 1e-9 * std::pow(spec.spacing, 4);
  for (std::size_t k = 0; k < t.triangle_count(); ++k)
    for (NodeId n = 0; n < t.node_count(); ++n) EXPECT_LE(incircle(corners(t, k), t.position[n]), tolerance);
}

TEST(RandomLattice, TrianglesAreCounterClockwiseAndTileTheRectangle) {
  const Triangulation t = build_random_lattice(kPlate);
  double area = 0.0;
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    const auto v = corners(t, k);
    const double twice_area = cross(v[1] - v[0], v[2] - v[0]);
    EXPECT_GT(twice_area, 0.0) << "triangle " << k;
    area += 0.5 * twice_area;
  }
  EXPECT_NEAR(area, kPlate.length * kPlate.height, 1e-12 * kPlate.length * kPlate.height);
  EXPECT_TRUE(isolated_nodes(t).empty());
}

TEST(RandomLattice, EulerCharacteristicOfTheTriangulatedRectangleIsOne) {
  for (const RandomLatticeSpec& spec : {kPlate, RandomLatticeSpec{1.0, 1.0, 0.05, 2}}) {
    const Triangulation t = build_random_lattice(spec);
    const auto v = static_cast<long>(t.node_count()), e = static_cast<long>(t.spring_count()),
               f = static_cast<long>(t.triangle_count());
    EXPECT_EQ(v - e + f, 1);
  }
}

TEST(RandomLattice, BoundaryNodesLieExactlyOnTheSidesAndBoundaryEdgesAlongThem) {
  const RandomLatticeSpec spec = kPlate;
  const Triangulation t = build_random_lattice(spec);
  const double r = random_lattice_min_distance(spec.spacing);
  for (const Vec2 corner :
       {Vec2{0.0, 0.0}, Vec2{spec.length, 0.0}, Vec2{0.0, spec.height}, Vec2{spec.length, spec.height}}) {
    EXPECT_EQ(
        std::count_if(t.position.begin(), t.position.end(), [&](Vec2 p) { return p.x == corner.x && p.y == corner.y; }),
        1);
  }
  for (const Vec2 p : t.position) {
    EXPECT_TRUE(p.x >= 0.0 && p.x <= spec.length && p.y >= 0.0 && p.y <= spec.height);
  }
  std::size_t boundary_edges = 0;
  for (SpringId s = 0; s < t.spring_count(); ++s) {
    const Vec2 a = t.position[t.spring_i[s]], b = t.position[t.spring_j[s]];
    const bool along_a_side = (a.x == 0.0 && b.x == 0.0) || (a.x == spec.length && b.x == spec.length) ||
                              (a.y == 0.0 && b.y == 0.0) || (a.y == spec.height && b.y == spec.height);
    EXPECT_EQ(t.spring_triangles[s] == 1, along_a_side) << "edge " << s;
    if (t.spring_triangles[s] != 1) continue;
    ++boundary_edges;
    // Boundary nodes are r to 2r apart (see side_subdivisions).
    EXPECT_GE(norm(b - a), r);
    EXPECT_LT(norm(b - a), 2.0 * r);
  }
  // The boundary edges chain the boundary nodes into one loop: as many of each.
  EXPECT_EQ(boundary_edges, static_cast<std::size_t>(std::count_if(t.position.begin(), t.position.end(),
                                                                   [&](Vec2 p) { return on_side(p, spec); })));
}

TEST(RandomLattice, MeanEdgeLengthIsTheSpacing) {
  for (const RandomLatticeSpec& spec : {RandomLatticeSpec{0.4, 0.1, 0.004, 1}, RandomLatticeSpec{0.4, 0.1, 0.004, 2},
                                        RandomLatticeSpec{0.3, 0.05, 0.002, 3}, RandomLatticeSpec{1.0, 1.0, 0.02, 4},
                                        RandomLatticeSpec{1.0, 0.5, 0.01, 5}}) {
    const Triangulation t = build_random_lattice(spec);
    double total = 0.0;
    for (SpringId s = 0; s < t.spring_count(); ++s)
      total += norm(t.position[t.spring_j[s]] - t.position[t.spring_i[s]]);
    EXPECT_NEAR(total / static_cast<double>(t.spring_count()), spec.spacing, 0.03 * spec.spacing)
        << spec.length << " x " << spec.height << " m, spacing " << spec.spacing << ", seed " << spec.seed;
  }
}

TEST(RandomLattice, NodeIdsIncreaseWithTheRowBandThenWithX) {
  // So a band schedule can cut the lattice into slabs of y.
  const Triangulation t = build_random_lattice(kPlate);
  for (NodeId n = 1; n < t.node_count(); ++n) {
    const Vec2 a = t.position[n - 1], b = t.position[n];
    const double band_a = std::floor(a.y / kPlate.spacing), band_b = std::floor(b.y / kPlate.spacing);
    EXPECT_LE(band_a, band_b);
    if (band_a == band_b) EXPECT_TRUE(a.x < b.x || (a.x == b.x && a.y < b.y));
  }
}

TEST(RandomLattice, CocircularQuadsTakeTheDiagonalAtTheirLowestNode) {
  // One spacing high, the rectangle's sides hold nodes above nodes: each
  // column pair (x1, 0), (x2, 0), (x1, B), (x2, B) is a rectangle, whose four
  // corners lie on one circle, where either diagonal is Delaunay. The lattice
  // must not leave the choice to CGAL's insertion order.
  const RandomLatticeSpec spec{0.5, 0.005, 0.005, 1};
  const Triangulation t = build_random_lattice(spec);
  const auto sides = triangles_of_springs(t);
  std::size_t cocircular = 0;
  for (SpringId s = 0; s < t.spring_count(); ++s) {
    if (t.spring_triangles[s] != 2) continue;
    const NodeId i = t.spring_i[s], j = t.spring_j[s];
    const NodeId a = opposite_node(t, sides[s][0], s), b = opposite_node(t, sides[s][1], s);
    const Vec2 pi = t.position[i], pj = t.position[j], pa = t.position[a], pb = t.position[b];
    // An axis-aligned rectangle with diagonal ij and corners a, b.
    const bool rectangle = (pa.x == pi.x && pa.y == pj.y && pb.x == pj.x && pb.y == pi.y) ||
                           (pa.x == pj.x && pa.y == pi.y && pb.x == pi.x && pb.y == pj.y);
    if (!rectangle) continue;
    ++cocircular;
    EXPECT_LT(std::min(i, j), std::min(a, b)) << "edge " << s;
  }
  EXPECT_GT(cocircular, 0u);  // the case the test is about does occur
}

TEST(RandomLattice, TheSmallestRectangleIsOneSpacingSquare) {
  const Triangulation t = build_random_lattice({0.01, 0.01, 0.01, 1});
  EXPECT_GE(t.node_count(), 4u);
  EXPECT_GE(t.triangle_count(), 2u);
  EXPECT_TRUE(isolated_nodes(t).empty());
}

TEST(RandomLattice, NodeEstimateIsWithinAFewPercent) {
  for (const RandomLatticeSpec& spec : {kPlate, RandomLatticeSpec{1.0, 1.0, 0.01, 2}}) {
    const auto estimate = static_cast<double>(random_lattice_node_estimate(spec));
    const auto built = static_cast<double>(build_random_lattice(spec).node_count());
    EXPECT_NEAR(estimate, built, 0.03 * built);
  }
}

TEST(RandomLattice, RefusesBadInputNamingTheParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf}) {
    EXPECT_NE(message_of({bad, 0.1, 0.01, 1}).find("length must be finite and > 0"), std::string::npos) << bad;
    EXPECT_NE(message_of({0.4, bad, 0.01, 1}).find("height must be finite and > 0"), std::string::npos) << bad;
    EXPECT_NE(message_of({0.4, 0.1, bad, 1}).find("spacing must be finite and > 0"), std::string::npos) << bad;
  }
  EXPECT_NE(message_of({0.4, 0.1, 0.2, 1}).find("spacing must be in (0, min(length, height)]"), std::string::npos);
  EXPECT_NE(message_of({0.4, 0.1, 0.5, 1}).find("spacing must be in (0, min(length, height)]"), std::string::npos);
  // 1 m^2 at a 1 um spacing: about 6e11 nodes, refused before anything is built.
  EXPECT_NE(message_of({1.0, 1.0, 1e-6, 1}).find("at most 2^30"), std::string::npos);
  EXPECT_GT(random_lattice_node_estimate({1.0, 1.0, 1e-6, 1}), 1ull << 30);
}

// ---------------------------------------------------------------------------
// Any domain: the lattice on the boundary of domain.hpp's primitives.

namespace {

// The single-edge-notched beam: 200 x 50 mm, notched from the middle of the
// bottom edge to mid-height, 2 mm wide (or as wide as given).
constexpr double kNotchX = 0.1, kNotchTip = 0.025;

Domain notched_beam(double width) {
  return Domain{{test::rectangle({0.0, 0.0}, {0.2, 0.05}), test::notch({kNotchX, 0.0}, {kNotchX, kNotchTip}, width)}};
}

struct DomainCase {
  const char* name;
  Domain domain;
  double spacing;
  long pieces, holes;             ///< for the Euler characteristic V - E + F = pieces - holes
  double notch_half_width = 0.0;  ///< > 0 for the notched beams
};

/// Each has 600 to 2500 nodes: milliseconds to build.
std::vector<DomainCase> domain_cases() {
  DomainPrimitive l;
  l.kind = DomainPrimitive::Kind::polygon;
  l.vertices = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.04}, {0.04, 0.04}, {0.04, 0.1}, {0.0, 0.1}};
  l.name = "L";
  return {
      {"plate with a hole",
       Domain{{test::rectangle({0.0, 0.0}, {0.2, 0.1}, false), test::disc({0.1, 0.05}, 0.02, true)}}, 0.004, 1, 1},
      {"Brazilian disc", Domain{{test::disc({0.0, 0.0}, 0.05, false)}}, 0.0025, 1, 0},
      // r = 2.8 mm: the notch (2 mm) is narrower than the minimum distance...
      {"notched beam, r > notch width", notched_beam(0.002), 0.004, 1, 0, 0.001},
      // ... and here (r = 1.8 mm) wider.
      {"notched beam, r < notch width", notched_beam(0.002), 0.0025, 1, 0, 0.001},
      // A saw cut 0.3 mm wide, narrower than a sampling cell (r / 1.5 = 1.9
      // mm): nodes facing each other across it share cells.
      {"notched beam, hairline notch", notched_beam(0.0003), 0.004, 1, 0, 0.00015},
      {"L-shape", Domain{{l}}, 0.004, 1, 0},
      {"two squares apart",
       Domain{{test::rectangle({0.0, 0.0}, {0.05, 0.05}, false), test::rectangle({0.051, 0.0}, {0.1, 0.05}, false)}},
       0.004, 2, 0},
      // Pinched: two squares that share one corner, one node there.
      {"two squares touching at a corner",
       Domain{{test::rectangle({0.0, 0.0}, {0.05, 0.05}, false), test::rectangle({0.05, 0.05}, {0.1, 0.1}, false)}},
       0.004, 1, 0},
  };
}

/// The loop edge (loop, first vertex) along which a and b both lie, within
/// `tolerance`; {-1, -1} for none.
std::array<long, 2> loop_edge_holding(const DomainBoundary& b, Vec2 p, Vec2 q, double tolerance) {
  auto distance = [](Vec2 x, Vec2 a, Vec2 c) {
    const Vec2 e = c - a;
    const double t = std::clamp(dot(x - a, e) / dot(e, e), 0.0, 1.0);
    return norm(x - (a + t * e));
  };
  for (std::size_t l = 0; l < b.loops.size(); ++l) {
    const auto& loop = b.loops[l];
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Vec2 a = loop[k], c = loop[(k + 1) % loop.size()];
      if (distance(p, a, c) <= tolerance && distance(q, a, c) <= tolerance)
        return {static_cast<long>(l), static_cast<long>(k)};
    }
  }
  return {-1, -1};
}

bool on_boundary(const DomainBoundary& b, Vec2 p, double tolerance) {
  return loop_edge_holding(b, p, p, tolerance)[0] >= 0;
}

}  // namespace

TEST(DomainLattice, TrianglesAreCounterClockwiseAndTileTheDomainsPolygon) {
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation t = build_random_lattice(b, c.spacing, 1);
    double area = 0.0;
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      const auto v = corners(t, k);
      const double twice_area = cross(v[1] - v[0], v[2] - v[0]);
      EXPECT_GT(twice_area, 0.0) << c.name << ", triangle " << k;
      area += 0.5 * twice_area;
    }
    EXPECT_NEAR(area, domain_area(b), 1e-12 * domain_area(b)) << c.name;
    EXPECT_TRUE(isolated_nodes(t).empty()) << c.name;
  }
}

TEST(DomainLattice, NoTriangleLiesOutsideTheDomainOrInItsHoleOrNotch) {
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation t = build_random_lattice(b, c.spacing, 2);
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      const auto v = corners(t, k);
      const Vec2 centroid = (1.0 / 3.0) * (v[0] + v[1] + v[2]);
      EXPECT_TRUE(domain_contains(b, centroid)) << c.name << ", triangle " << k;
    }
    // Nor does any spring leave it (its midpoint would be outside).
    for (SpringId s = 0; s < t.spring_count(); ++s)
      EXPECT_TRUE(domain_contains(b, 0.5 * (t.position[t.spring_i[s]] + t.position[t.spring_j[s]]))) << c.name;
  }
  // The hole and the notch by their own geometry, not through domain_contains.
  const std::vector<DomainCase> cases = domain_cases();
  {
    const DomainCase& c = cases[0];
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 2);
    const double inradius = 0.02 * std::cos(std::numbers::pi / 32.0);  // of the hole's 32-gon
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      const auto v = corners(t, k);
      EXPECT_GT(norm((1.0 / 3.0) * (v[0] + v[1] + v[2]) - Vec2{0.1, 0.05}), inradius) << "triangle " << k;
    }
  }
  for (const DomainCase& c : cases) {
    if (c.notch_half_width == 0.0) continue;
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 2);
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      const auto v = corners(t, k);
      const Vec2 centroid = (1.0 / 3.0) * (v[0] + v[1] + v[2]);
      EXPECT_FALSE(std::abs(centroid.x - kNotchX) < c.notch_half_width && centroid.y < kNotchTip)
          << c.name << ", triangle " << k;
    }
    for (const Vec2 p : t.position)
      EXPECT_FALSE(std::abs(p.x - kNotchX) < 0.999 * c.notch_half_width && p.y < kNotchTip) << c.name;
  }
}

TEST(DomainLattice, NoSpringCrossesTheNotch) {
  // The flanks are closer than r but for one case: only the boundary edges
  // (constraints) keep them unjoined.
  for (const DomainCase& c : domain_cases()) {
    if (c.notch_half_width == 0.0) continue;
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 3);
    std::size_t across = 0;
    for (SpringId s = 0; s < t.spring_count(); ++s) {
      const Vec2 a = t.position[t.spring_i[s]], b = t.position[t.spring_j[s]];
      if ((a.x - kNotchX) * (b.x - kNotchX) >= 0.0) continue;  // both on one side
      ++across;
      // Where it passes the notch's middle line, it is above the tip.
      const double y = a.y + (kNotchX - a.x) * (b.y - a.y) / (b.x - a.x);
      EXPECT_GE(y, kNotchTip * (1.0 - 1e-12)) << c.name << ", spring " << s;
    }
    EXPECT_GT(across, 5u) << c.name;  // above the tip the beam holds together
  }
}

TEST(DomainLattice, BoundaryEdgesRunAlongTheLoopsAndEveryCornerIsANode) {
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation t = build_random_lattice(b, c.spacing, 4);
    const double tolerance = 1e-12 * 0.2;
    std::size_t boundary_springs = 0;
    for (SpringId s = 0; s < t.spring_count(); ++s) {
      const Vec2 p = t.position[t.spring_i[s]], q = t.position[t.spring_j[s]];
      const bool along_an_edge = loop_edge_holding(b, p, q, tolerance)[0] >= 0;
      EXPECT_EQ(t.spring_triangles[s] == 1, along_an_edge) << c.name << ", spring " << s;
      boundary_springs += t.spring_triangles[s] == 1;
    }
    // The boundary springs chain the boundary nodes into the loops: as many
    // of each, but for a corner where the boundary passes twice (a pinch),
    // which is one node and two more springs.
    const auto boundary_nodes =
        std::count_if(t.position.begin(), t.position.end(), [&](Vec2 p) { return on_boundary(b, p, tolerance); });
    std::vector<std::array<double, 2>> corners_met;
    for (const auto& loop : b.loops)
      for (const Vec2 corner : loop) corners_met.push_back({corner.x, corner.y});
    std::sort(corners_met.begin(), corners_met.end());
    const auto passes_again = static_cast<long>(corners_met.size()) -
                              (std::unique(corners_met.begin(), corners_met.end()) - corners_met.begin());
    EXPECT_EQ(static_cast<long>(boundary_springs), boundary_nodes + passes_again) << c.name;
    // Every corner is one node.
    for (const auto& loop : b.loops)
      for (const Vec2 corner : loop)
        EXPECT_EQ(std::count_if(t.position.begin(), t.position.end(),
                                [&](Vec2 p) { return p.x == corner.x && p.y == corner.y; }),
                  1)
            << c.name << ", corner (" << corner.x << ", " << corner.y << ")";
  }
}

TEST(DomainLattice, InteriorNodesAreAtLeastTheMinimumDistanceFromEveryNode) {
  // By brute force: across a notch the nearest node need not be a neighbour.
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation t = build_random_lattice(b, c.spacing, 5);
    const double r = random_lattice_min_distance(c.spacing);
    std::vector<bool> interior(t.node_count());
    for (NodeId n = 0; n < t.node_count(); ++n) interior[n] = !on_boundary(b, t.position[n], 1e-12 * 0.2);
    double shortest2 = std::numeric_limits<double>::infinity();
    for (NodeId i = 0; i < t.node_count(); ++i) {
      if (!interior[i]) continue;
      for (NodeId j = 0; j < t.node_count(); ++j) {
        if (j == i) continue;
        const Vec2 d = t.position[j] - t.position[i];
        shortest2 = std::min(shortest2, dot(d, d));
      }
    }
    EXPECT_GE(shortest2, r * r) << c.name;
    EXPECT_GT(std::count(interior.begin(), interior.end(), true), 100) << c.name;
  }
}

TEST(DomainLattice, NoNodeIsInsideTheCircumcircleOfANeighbouringTriangle) {
  // Inside the domain the triangulation is Delaunay: every interior edge is
  // unconstrained (only boundary edges are constraints).
  for (const DomainCase& c : domain_cases()) {
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 6);
    const double tolerance = 1e-9 * std::pow(c.spacing, 4);
    const auto sides = triangles_of_springs(t);
    for (SpringId s = 0; s < t.spring_count(); ++s) {
      if (t.spring_triangles[s] != 2) continue;
      for (int k = 0; k < 2; ++k) {
        const std::size_t here = sides[s][k], there = sides[s][1 - k];
        EXPECT_LE(incircle(corners(t, here), t.position[opposite_node(t, there, s)]), tolerance)
            << c.name << ", edge " << s;
      }
    }
  }
}

TEST(DomainLattice, EulerCharacteristicIsPiecesMinusHoles) {
  for (const DomainCase& c : domain_cases()) {
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 7);
    const auto v = static_cast<long>(t.node_count()), e = static_cast<long>(t.spring_count()),
               f = static_cast<long>(t.triangle_count());
    EXPECT_EQ(v - e + f, c.pieces - c.holes) << c.name;
  }
}

TEST(DomainLattice, TheSameSeedGivesBitwiseTheSameLatticeAndAnotherSeedAnotherOne) {
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation x = build_random_lattice(b, c.spacing, 8);
    const Triangulation y = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 8);
    ASSERT_EQ(x.node_count(), y.node_count()) << c.name;
    EXPECT_EQ(std::memcmp(x.position.data(), y.position.data(), x.node_count() * sizeof(Vec2)), 0) << c.name;
    EXPECT_EQ(x.triangle_nodes, y.triangle_nodes) << c.name;
    const Triangulation z = build_random_lattice(b, c.spacing, 9);
    EXPECT_FALSE(z.node_count() == x.node_count() &&
                 std::memcmp(x.position.data(), z.position.data(), x.node_count() * sizeof(Vec2)) == 0)
        << c.name;
  }
}

TEST(DomainLattice, NodeIdsIncreaseWithTheRowBandThenWithXAndTrianglesAreSorted) {
  for (const DomainCase& c : domain_cases()) {
    const Triangulation t = build_random_lattice(domain_boundary(c.domain, c.spacing), c.spacing, 10);
    for (NodeId n = 1; n < t.node_count(); ++n) {
      const Vec2 a = t.position[n - 1], b = t.position[n];
      const double band_a = std::floor(a.y / c.spacing), band_b = std::floor(b.y / c.spacing);
      EXPECT_LE(band_a, band_b) << c.name;
      if (band_a == band_b) EXPECT_TRUE(a.x < b.x || (a.x == b.x && a.y < b.y)) << c.name;
    }
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      const NodeId* v = &t.triangle_nodes[3 * k];
      EXPECT_LT(v[0], v[1]);
      EXPECT_LT(v[0], v[2]);
      if (k > 0) EXPECT_TRUE(std::lexicographical_compare(v - 3, v, v, v + 3));
    }
  }
}

TEST(DomainLattice, MeanEdgeLengthAndNodeCountAreThoseOfTheRectangle) {
  // The rectangle's constants carry over: the fit of the node count
  // (area / r^2 and perimeter / r) and r = spacing / 1.4187.
  for (const DomainCase& c : domain_cases()) {
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    const Triangulation t = build_random_lattice(b, c.spacing, 11);
    double total = 0.0;
    for (SpringId s = 0; s < t.spring_count(); ++s)
      total += norm(t.position[t.spring_j[s]] - t.position[t.spring_i[s]]);
    EXPECT_NEAR(total / static_cast<double>(t.spring_count()), c.spacing, 0.03 * c.spacing) << c.name;
    const auto estimate = static_cast<double>(random_lattice_node_estimate(b, c.spacing));
    EXPECT_NEAR(estimate, static_cast<double>(t.node_count()), 0.03 * static_cast<double>(t.node_count())) << c.name;
  }
}

TEST(DomainLattice, ARectangleAsADomainHasTheRectanglesBoundaryNodes) {
  // Only the order in which they seed the sampling differs.
  const Triangulation spec = build_random_lattice(kPlate);
  const DomainBoundary b =
      domain_boundary(Domain{{test::rectangle({0.0, 0.0}, {kPlate.length, kPlate.height}, false)}}, kPlate.spacing);
  const Triangulation domain = build_random_lattice(b, kPlate.spacing, kPlate.seed);
  auto boundary_of = [](const Triangulation& t) {
    std::vector<std::array<double, 2>> out;
    for (const Vec2 p : t.position)
      if (on_side(p, kPlate)) out.push_back({p.x, p.y});
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(boundary_of(spec), boundary_of(domain));
  EXPECT_NEAR(static_cast<double>(domain.node_count()), static_cast<double>(spec.node_count()),
              0.02 * static_cast<double>(spec.node_count()));
}

TEST(DomainLattice, RefusesBadBoundariesNamingTheRule) {
  auto message = [](const DomainBoundary& b, double spacing) -> std::string {
    try {
      (void)build_random_lattice(b, spacing, 1);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  const DomainBoundary square{{{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan})
    EXPECT_NE(message(square, bad).find("spacing must be finite and > 0"), std::string::npos);
  EXPECT_NE(message(DomainBoundary{}, 0.1).find("no boundary loops"), std::string::npos);
  EXPECT_NE(message(DomainBoundary{{{{0.0, 0.0}, {1.0, 0.0}}}}, 0.1).find("at least 3"), std::string::npos);
  EXPECT_NE(message(DomainBoundary{{{{0.0, 0.0}, {nan, 0.0}, {0.0, 1.0}}}}, 0.1).find("not finite"), std::string::npos);
  EXPECT_NE(message(square, 1e-6).find("at most 2^30"), std::string::npos);
  EXPECT_NE(message(DomainBoundary{{{{0.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}, {1.0, 0.0}}}}, 0.1).find("enclose no area"),
            std::string::npos);  // clockwise: a hole with nothing around it
  // A vertex given twice is one node.
  const Triangulation twice =
      build_random_lattice(DomainBoundary{{{{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}}}, 0.1, 1);
  EXPECT_NEAR(static_cast<double>(twice.node_count()),
              static_cast<double>(build_random_lattice(square, 0.1, 1).node_count()),
              0.1 * static_cast<double>(twice.node_count()));
  EXPECT_TRUE(isolated_nodes(twice).empty());
  // A bow tie with lobes of unequal area: its edges cross.
  EXPECT_NE(message(DomainBoundary{{{{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}, {0.0, 2.0}}}}, 0.2).find("crosses itself"),
            std::string::npos);
}

// Strip by strip: the Delaunay of each strip of row bands with its guard
// rows, certified face by face, gives the whole triangulation's triangles to
// the bit (random_lattice.cpp), on rectangles and on every domain above:
// holes, notches narrower than a sampling cell, pinched corners, pieces apart.

namespace {

void expect_same_lattice(const Triangulation& a, const Triangulation& b) {
  ASSERT_EQ(a.node_count(), b.node_count());
  for (std::size_t n = 0; n < a.node_count(); ++n) {
    ASSERT_EQ(a.position[n].x, b.position[n].x) << "node " << n;
    ASSERT_EQ(a.position[n].y, b.position[n].y) << "node " << n;
  }
  ASSERT_EQ(a.triangle_nodes, b.triangle_nodes);
  EXPECT_EQ(a.spring_i, b.spring_i);
  EXPECT_EQ(a.spring_j, b.spring_j);
  EXPECT_EQ(a.spring_triangles, b.spring_triangles);
  EXPECT_EQ(a.triangle_springs, b.triangle_springs);
}

}  // namespace

TEST(RandomLattice, StripByStripIsTheWholeDelaunayToTheBit) {
  // Strips of a few rows, so that every strip's guard is tested; a rectangle
  // one spacing high has cocircular quads on its sides.
  for (const RandomLatticeSpec& spec :
       {RandomLatticeSpec{0.4, 0.1, 0.002, 1}, RandomLatticeSpec{0.1, 0.3, 0.003, 2},
        RandomLatticeSpec{0.05, 0.05, 0.001, 3}, RandomLatticeSpec{0.5, 0.005, 0.005, 1},
        RandomLatticeSpec{0.2, 0.2, 0.0047, 11}}) {
    SCOPED_TRACE(testing::Message() << spec.length << " x " << spec.height << " at " << spec.spacing << ", seed "
                                    << spec.seed);
    const Triangulation whole = build_random_lattice(spec, 0);
    for (const std::size_t rows : {1, 2, 5, 13, 40}) {
      SCOPED_TRACE(testing::Message() << rows << " rows a strip");
      expect_same_lattice(build_random_lattice(spec, rows), whole);
    }
  }
}

TEST(DomainLattice, StripByStripIsTheWholeDelaunayToTheBit) {
  for (const DomainCase& c : domain_cases()) {
    SCOPED_TRACE(c.name);
    const DomainBoundary b = domain_boundary(c.domain, c.spacing);
    for (const std::uint64_t seed : {1, 4}) {
      const Triangulation whole = build_random_lattice(b, c.spacing, seed, 0);
      for (const std::size_t rows : {1, 3, 8}) {
        SCOPED_TRACE(testing::Message() << "seed " << seed << ", " << rows << " rows a strip");
        expect_same_lattice(build_random_lattice(b, c.spacing, seed, rows), whole);
      }
    }
  }
}
