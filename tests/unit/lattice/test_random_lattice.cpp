// The seeded random lattice: a Poisson-disc sample over a rectangle, nodes
// exactly on its sides, and its Delaunay triangulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/lattice/random_lattice.hpp"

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
