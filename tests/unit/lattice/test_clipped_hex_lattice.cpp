// The paper's lattice at any angle on any domain: its springs all one
// length L along three directions 60 degrees apart, every triangle inside the
// domain and the domain covered up to a staircase one triangle deep, no spring
// across a hole or notch, and at angle 0 on a rectangle the paper's lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "latdem/lattice/clipped_hex_lattice.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "support/domain_parts.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kPi = std::numbers::pi;

/// Whether segment pq crosses segment ab at a point inside both.
bool segments_cross(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  const double pa = cross(q - p, a - p), pb = cross(q - p, b - p);
  const double ap = cross(b - a, p - a), aq = cross(b - a, q - a);
  return pa * pb < 0.0 && ap * aq < 0.0;
}

// A 200 x 100 mm plate with a central hole of radius 20 mm.
const Domain kPlateWithHole{{test::rectangle({0.0, 0.0}, {0.2, 0.1}), test::disc({0.1, 0.05}, 0.02, true)}};

}  // namespace

TEST(ClippedHexLattice, AtAngleZeroOnARectangleItIsThePapersLattice) {
  const LatticeGeometry g = lattice_geometry_from_subdivisions(0.2, 0.1, 20);
  const HexLattice paper = build_hex_lattice(g);
  const DomainBoundary rectangle = domain_boundary(Domain{{test::rectangle({0.0, 0.0}, {0.2, 0.1})}}, g.spacing);
  const Triangulation clipped = build_clipped_hex_lattice(rectangle, {g.spacing, 0.0, {0.0, 0.0}});
  ASSERT_EQ(clipped.node_count(), paper.node_count());
  EXPECT_EQ(clipped.spring_count(), paper.spring_count());
  EXPECT_EQ(clipped.triangle_count(), paper.triangle_count());
  // Same points (in another order): each clipped node is a paper node.
  std::vector<Vec2> a = paper.position, b = clipped.position;
  const auto by_xy = [](Vec2 p, Vec2 q) { return p.y != q.y ? p.y < q.y : p.x < q.x; };
  std::sort(a.begin(), a.end(), by_xy);
  std::sort(b.begin(), b.end(), by_xy);
  for (std::size_t n = 0; n < a.size(); ++n) EXPECT_LE(norm(a[n] - b[n]), 1e-12 * g.spacing) << n;
}

TEST(ClippedHexLattice, EverySpringIsOneSpacingLongAlongThreeDirectionsAtTheAngle) {
  const double L = 0.004;
  for (const double angle : {0.0, 17.0, 30.0, 45.0, -75.5}) {
    const Triangulation t = build_clipped_hex_lattice(domain_boundary(kPlateWithHole, L), {L, angle, {0.01, 0.003}});
    for (std::size_t e = 0; e < t.spring_count(); ++e) {
      const Vec2 d = t.position[t.spring_j[e]] - t.position[t.spring_i[e]];
      ASSERT_NEAR(norm(d), L, 1e-12) << "angle " << angle << ", spring " << e;
      // The direction's angle against the lattice's first direction is a multiple of 60 degrees.
      const double relative = std::atan2(d.y, d.x) * 180.0 / kPi - angle;
      const double off = std::remainder(relative, 60.0);
      ASSERT_NEAR(off, 0.0, 1e-9) << "angle " << angle << ", spring " << e;
    }
  }
}

TEST(ClippedHexLattice, TrianglesLieInsideTheDomainAndCoverItToAStaircaseOneTriangleDeep) {
  const double L = 0.002;
  const DomainBoundary boundary = domain_boundary(kPlateWithHole, L);
  for (const double angle : {0.0, 10.0, 30.0}) {
    const Triangulation t = build_clipped_hex_lattice(boundary, {L, angle, {0.0, 0.0}});
    for (std::size_t k = 0; k < t.triangle_count(); ++k) {
      ASSERT_GT(test::triangle_area(t, k), 0.0);
      const Vec2 centroid =
          (1.0 / 3.0) * (t.position[t.triangle_nodes[3 * k]] + t.position[t.triangle_nodes[3 * k + 1]] +
                         t.position[t.triangle_nodes[3 * k + 2]]);
      ASSERT_TRUE(domain_contains(boundary, centroid)) << "angle " << angle << ", triangle " << k;
    }
    // What is missing is a strip along the boundary at most one triangle
    // height (sqrt(3)/2 L) deep; nothing is added.
    const double missing = domain_area(boundary) - test::total_area(t);
    EXPECT_GE(missing, -1e-12) << "angle " << angle;
    EXPECT_LE(missing, domain_perimeter(boundary) * std::sqrt(3.0) / 2.0 * L) << "angle " << angle;
  }
}

TEST(ClippedHexLattice, NoSpringCrossesANotchNarrowerThanTheSpacing) {
  const double L = 0.004;
  // 200 x 50 mm beam, a notch 1 mm wide (a quarter of L) from the bottom to mid-height.
  const Domain beam{{test::rectangle({0.0, 0.0}, {0.2, 0.05}), test::notch({0.1, 0.0}, {0.1, 0.025}, 0.001)}};
  for (const double angle : {0.0, 30.0, 7.0}) {
    const Triangulation t = build_clipped_hex_lattice(domain_boundary(beam, L), {L, angle, {0.0, 0.0}});
    for (std::size_t e = 0; e < t.spring_count(); ++e) {
      ASSERT_FALSE(segments_cross(t.position[t.spring_i[e]], t.position[t.spring_j[e]], {0.1, 0.0}, {0.1, 0.025}))
          << "angle " << angle << ": spring " << e << " crosses the notch";
    }
  }
}

TEST(ClippedHexLattice, AHoleSmallerThanATriangleStillRemovesTheTrianglesOverIt) {
  const double L = 0.01;
  // A hole of radius L/5 centred in an up triangle of the lattice at angle 0.
  const Vec2 centre{0.05 + 0.5 * L, 0.05 + std::sqrt(3.0) / 6.0 * L};
  const Domain plate{{test::rectangle({0.0, 0.0}, {0.1, 0.1}), test::disc(centre, 0.2 * L, true)}};
  const DomainBoundary boundary = domain_boundary(plate, 0.05 * L);
  const Triangulation t = build_clipped_hex_lattice(boundary, {L, 0.0, {0.0, 0.0}});
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    const Vec2 a = t.position[t.triangle_nodes[3 * k]], b = t.position[t.triangle_nodes[3 * k + 1]],
               c = t.position[t.triangle_nodes[3 * k + 2]];
    const bool covers = cross(b - a, centre - a) > 0 && cross(c - b, centre - b) > 0 && cross(a - c, centre - c) > 0;
    ASSERT_FALSE(covers) << "triangle " << k << " covers the hole";
  }
}

TEST(ClippedHexLattice, TurningBySixtyDegreesAboutANodeGivesTheSameLattice) {
  // The lattice is symmetric under a turn of 60 degrees about any node, and
  // so is a regular hexagon about its centre: the same points, to round-off.
  // Its radius, 10.37 L, keeps every node clear of its sides.
  const double L = 0.003;
  std::vector<Vec2> corners;
  for (int k = 0; k < 6; ++k) corners.push_back({10.37 * L * std::cos(k * kPi / 3), 10.37 * L * std::sin(k * kPi / 3)});
  const DomainBoundary hexagon = domain_boundary(Domain{{test::polygon(corners)}}, L);
  const Triangulation a = build_clipped_hex_lattice(hexagon, {L, 0.0, {0.0, 0.0}});
  const Triangulation b = build_clipped_hex_lattice(hexagon, {L, 60.0, {0.0, 0.0}});
  ASSERT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.triangle_count(), b.triangle_count());
  for (std::size_t n = 0; n < a.node_count(); ++n) {
    double nearest = 1.0;
    for (const Vec2 q : b.position) nearest = std::min(nearest, norm(a.position[n] - q));
    ASSERT_LE(nearest, 1e-12) << "node " << n;
  }
}

TEST(ClippedHexLattice, NodesComeInRowBandsOfTheSpacingAndTheSameSpecGivesTheSameBits) {
  const double L = 0.004;
  const DomainBoundary boundary = domain_boundary(kPlateWithHole, L);
  const Triangulation a = build_clipped_hex_lattice(boundary, {L, 23.0, {0.001, 0.002}});
  const Triangulation b = build_clipped_hex_lattice(boundary, {L, 23.0, {0.001, 0.002}});
  for (std::size_t n = 1; n < a.node_count(); ++n)
    ASSERT_LE(std::floor(a.position[n - 1].y / L), std::floor(a.position[n].y / L)) << n;
  ASSERT_EQ(a.node_count(), b.node_count());
  for (std::size_t n = 0; n < a.node_count(); ++n) {
    ASSERT_EQ(a.position[n].x, b.position[n].x);
    ASSERT_EQ(a.position[n].y, b.position[n].y);
  }
  EXPECT_EQ(a.triangle_nodes, b.triangle_nodes);
  EXPECT_TRUE(isolated_nodes(a).empty());
}

TEST(ClippedHexLattice, RefusesBadParametersNamingThem) {
  const DomainBoundary boundary = domain_boundary(kPlateWithHole, 0.004);
  const auto message = [&](ClippedHexLatticeSpec spec) {
    try {
      (void)build_clipped_hex_lattice(boundary, spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({0.0, 0.0, {}}).find("lattice.spacing"), std::string::npos);
  EXPECT_NE(message({-1.0, 0.0, {}}).find("lattice.spacing"), std::string::npos);
  EXPECT_NE(message({0.004, std::nan(""), {}}).find("lattice.angle"), std::string::npos);
  EXPECT_NE(message({0.5, 0.0, {}}).find("refine lattice.spacing"), std::string::npos);
  EXPECT_NE(message({1e-7, 0.0, {}}).find("2^30"), std::string::npos);
  // An origin far off: its node indices would not fit a long long (found by
  // fuzzing, tests/fuzz/regressions/ub-clipped-hex-origin-far.toml), and
  // well before that the nodes would lose their spacing to rounding.
  EXPECT_NE(message({0.004, 30.0, {1e300, 0.0}}).find("lattice.origin (1e+300, 0) m lies 2.5e+302 spacings"),
            std::string::npos);
  EXPECT_NE(message({0.004, 30.0, {0.2 + 4001.0, 0.0}}).find("lattice.origin"), std::string::npos);
  // Up to 1e6 spacings off is allowed.
  EXPECT_EQ(message({0.004, 30.0, {0.2 + 3999.996, 0.05}}), "no error");
}
