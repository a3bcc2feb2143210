// A specimen's shape: primitives joined and cut in order, as closed loops of
// doubles (outer counter-clockwise, holes clockwise), its area and which
// points it contains, and every input it refuses, naming the part.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/lattice/domain.hpp"
#include "support/domain_parts.hpp"

using namespace latdem;

namespace {

constexpr double kPi = std::numbers::pi;

using test::disc;
using test::notch;
using test::polygon;
using test::rectangle;

// The four specimens of issue 12, in metres.
// A 200 x 100 mm plate with a central hole of radius 20 mm.
const Domain kPlateWithHole{
    {rectangle({0.0, 0.0}, {0.2, 0.1}, false, "domain.parts[0]"), disc({0.1, 0.05}, 0.02, true, "domain.parts[1]")}};
// The Brazilian disc: radius 50 mm.
const Domain kBrazilianDisc{{disc({0.0, 0.0}, 0.05, false, "domain.parts[0]")}};
// A 200 x 50 mm beam notched from the middle of its bottom edge to mid-height, 2 mm wide.
const Domain kNotchedBeam{{rectangle({0.0, 0.0}, {0.2, 0.05}, false, "domain.parts[0]"),
                           notch({0.1, 0.0}, {0.1, 0.025}, 0.002, "domain.parts[1]")}};
// A 100 x 100 mm L: the square without its upper right 60 x 60 mm.
const Domain kLShape{
    {polygon({{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.04}, {0.04, 0.04}, {0.04, 0.1}, {0.0, 0.1}}, false, "domain.parts[0]")}};

double signed_area(const std::vector<Vec2>& loop) {
  double twice = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) twice += cross(loop[k], loop[(k + 1) % loop.size()]);
  return 0.5 * twice;
}

/// The area of the regular n-gon inscribed in a circle of radius R.
double inscribed_polygon_area(double radius, std::size_t sides) {
  const auto n = static_cast<double>(sides);
  return 0.5 * n * radius * radius * std::sin(2.0 * kPi / n);
}

std::string message_of(const Domain& domain, double spacing = 0.004) {
  try {
    (void)domain_boundary(domain, spacing);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

/// The even-odd rule over every edge, without DomainLocator's slabs.
bool inside_brute_force(const DomainBoundary& b, Vec2 p) {
  bool inside = false;
  for (const auto& loop : b.loops) {
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Vec2 a = loop[k], c = loop[(k + 1) % loop.size()];
      if ((a.y > p.y) != (c.y > p.y) && p.x < a.x + (p.y - a.y) * (c.x - a.x) / (c.y - a.y)) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

TEST(DiscPolygon, VerticesLieOnTheCircleToAFewUlpsWithoutLibm) {
  const Vec2 centre{0.1, 0.05};
  const double radius = 0.02;
  for (const std::size_t n : {12u, 32u, 126u, 1000u, 1131u, 100003u}) {
    const std::vector<Vec2> v = disc_polygon(centre, radius, n);
    ASSERT_EQ(v.size(), n);
    double worst = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      worst = std::max(worst, std::abs(norm(v[k] - centre) - radius));
      // The same points as libm's, to rounding (libm is only the check here).
      const double angle = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(n);
      EXPECT_NEAR(v[k].x, centre.x + radius * std::cos(angle), 1e-16) << k << " of " << n;
      EXPECT_NEAR(v[k].y, centre.y + radius * std::sin(angle), 1e-16) << k << " of " << n;
    }
    // Measured: at most 1.4e-17 m here (7e-16 R): the rounding of centre +
    // R (cos, sin) to the ulp of the centre's coordinates dominates; on the
    // unit circle at the origin |x^2 + y^2 - 1| <= 2.2e-16 (one ulp).
    EXPECT_LT(worst, 1e-14 * radius) << n;
  }
  // Quarter turns are exact: with n a multiple of 4 the polygon has vertices
  // exactly at the top, left and bottom of the circle.
  const std::vector<Vec2> v = disc_polygon({0.0, 0.0}, 1.0, 40);
  EXPECT_EQ(v[0].x, 1.0);
  EXPECT_EQ(v[0].y, 0.0);
  EXPECT_EQ(v[10].x, 0.0);
  EXPECT_EQ(v[10].y, 1.0);
  EXPECT_EQ(v[20].x, -1.0);
  EXPECT_EQ(v[30].y, -1.0);
}

TEST(DiscPolygon, SidesAreAtMostTheSpacingAndAtLeastTwelve) {
  EXPECT_EQ(disc_polygon_sides(0.02, 0.004), 32u);    // ceil(2 pi 5) = 32
  EXPECT_EQ(disc_polygon_sides(0.05, 0.0025), 128u);  // ceil(2 pi 20) = 126, up to a multiple of 4
  EXPECT_EQ(disc_polygon_sides(0.001, 0.004), 12u);   // a hole smaller than the spacing stays a 12-gon
  EXPECT_THROW((void)disc_polygon_sides(1.0, 1e-8), std::invalid_argument);
}

TEST(DomainBoundary, TheBrazilianDiscIsTheInscribedRegularPolygon) {
  const double spacing = 0.0025, radius = 0.05;
  const DomainBoundary b = domain_boundary(kBrazilianDisc, spacing);
  ASSERT_EQ(b.loops.size(), 1u);
  const std::size_t n = disc_polygon_sides(radius, spacing);
  EXPECT_EQ(b.loops[0].size(), n);
  EXPECT_GT(signed_area(b.loops[0]), 0.0);  // counter-clockwise
  const double area = domain_area(b);
  EXPECT_NEAR(area, inscribed_polygon_area(radius, n), 1e-13 * area);
  // The polygonization error: pi R^2 - A = pi R^2 (1 - sin(x) / x), x = 2 pi / n,
  // between 0 and pi R^2 x^2 / 6 (here 4.2e-4 of the disc's area).
  const double deficit = kPi * radius * radius - area, x = 2.0 * kPi / static_cast<double>(n);
  EXPECT_GT(deficit, 0.0);
  EXPECT_LE(deficit, kPi * radius * radius * x * x / 6.0);
  EXPECT_GE(deficit, kPi * radius * radius * (x * x / 6.0 - x * x * x * x / 120.0));
  EXPECT_NEAR(domain_perimeter(b), 2.0 * static_cast<double>(n) * radius * std::sin(kPi / static_cast<double>(n)),
              1e-13);
  // Each loop starts at its lowest vertex.
  for (const Vec2 v : b.loops[0]) EXPECT_LE(b.loops[0][0].y, v.y);
}

TEST(DomainBoundary, ThePlateWithAHoleIsAnOuterLoopAndAClockwiseHole) {
  const DomainBoundary b = domain_boundary(kPlateWithHole, 0.004);
  ASSERT_EQ(b.loops.size(), 2u);
  EXPECT_EQ(b.loops[0].size(), 4u);
  EXPECT_EQ(b.loops[1].size(), 32u);
  EXPECT_GT(signed_area(b.loops[0]), 0.0);
  EXPECT_LT(signed_area(b.loops[1]), 0.0);
  const double area = 0.2 * 0.1 - inscribed_polygon_area(0.02, 32);
  EXPECT_NEAR(domain_area(b), area, 1e-12 * area);

  EXPECT_TRUE(domain_contains(b, {0.01, 0.01}));
  EXPECT_TRUE(domain_contains(b, {0.1, 0.05 + 0.021}));  // just outside the hole
  EXPECT_FALSE(domain_contains(b, {0.1, 0.05}));         // the hole's centre
  const double inradius = 0.02 * std::cos(kPi / 32.0);   // of the hole's polygon
  EXPECT_FALSE(domain_contains(b, {0.1 + 0.999 * inradius, 0.05}));
  EXPECT_TRUE(domain_contains(b, {0.1 + 1.0001 * 0.02, 0.05}));
  EXPECT_TRUE(domain_contains(b, {0.0, 0.0}));     // a corner
  EXPECT_TRUE(domain_contains(b, {0.1, 0.0}));     // a side
  EXPECT_TRUE(domain_contains(b, b.loops[1][5]));  // a vertex of the hole
  EXPECT_FALSE(domain_contains(b, {-1e-6, 0.05}));
  EXPECT_FALSE(domain_contains(b, {0.2 + 1e-6, 0.05}));
  EXPECT_FALSE(domain_contains(b, {0.1, 0.1 + 1e-6}));
}

TEST(DomainBoundary, TheNotchedBeamHasTheSlotInItsOneLoop) {
  const DomainBoundary b = domain_boundary(kNotchedBeam, 0.004);
  ASSERT_EQ(b.loops.size(), 1u);
  // The notch's corners are exact: the axis-aligned unit normal is (-1, 0),
  // so they are from and to +- width / 2 as doubles.
  const double left = 0.1 - 0.001, right = 0.1 + 0.001;
  const std::vector<Vec2> expected{{0.0, 0.0},   {left, 0.0}, {left, 0.025}, {right, 0.025},
                                   {right, 0.0}, {0.2, 0.0},  {0.2, 0.05},   {0.0, 0.05}};
  ASSERT_EQ(b.loops[0].size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(b.loops[0][k].x, expected[k].x) << "vertex " << k;
    EXPECT_EQ(b.loops[0][k].y, expected[k].y) << "vertex " << k;
  }
  const double area = 0.2 * 0.05 - (right - left) * 0.025;
  EXPECT_NEAR(domain_area(b), area, 1e-14 * area);

  EXPECT_FALSE(domain_contains(b, {0.1, 0.01}));  // in the slot
  EXPECT_FALSE(domain_contains(b, {0.1, 0.0249}));
  EXPECT_TRUE(domain_contains(b, {0.1, 0.025}));  // the notch's tip is on the boundary
  EXPECT_TRUE(domain_contains(b, {0.1, 0.03}));   // above the tip
  EXPECT_TRUE(domain_contains(b, {0.0985, 0.01}));
  EXPECT_TRUE(domain_contains(b, {0.1015, 0.01}));
}

TEST(DomainBoundary, TheLShapeKeepsItsReentrantCornerWhicheverWayItIsGiven) {
  const DomainBoundary b = domain_boundary(kLShape, 0.004);
  ASSERT_EQ(b.loops.size(), 1u);
  EXPECT_EQ(b.loops[0].size(), 6u);
  EXPECT_NEAR(domain_area(b), 0.1 * 0.1 - 0.06 * 0.06, 1e-15);
  EXPECT_TRUE(domain_contains(b, {0.02, 0.08}));
  EXPECT_TRUE(domain_contains(b, {0.08, 0.02}));
  EXPECT_TRUE(domain_contains(b, {0.04, 0.04}));  // the reentrant corner
  EXPECT_FALSE(domain_contains(b, {0.07, 0.07}));

  std::vector<Vec2> clockwise = kLShape.parts[0].vertices;
  std::reverse(clockwise.begin(), clockwise.end());
  const DomainBoundary c = domain_boundary(Domain{{polygon(clockwise, false, "p")}}, 0.004);
  ASSERT_EQ(c.loops.size(), 1u);
  ASSERT_EQ(c.loops[0].size(), b.loops[0].size());
  for (std::size_t k = 0; k < b.loops[0].size(); ++k) {
    EXPECT_EQ(c.loops[0][k].x, b.loops[0][k].x);
    EXPECT_EQ(c.loops[0][k].y, b.loops[0][k].y);
  }
}

TEST(DomainBoundary, StraightVerticesAreDroppedAndCornersKept) {
  // Two squares side by side: one 2 x 1 rectangle, four corners.
  const DomainBoundary joined = domain_boundary(
      Domain{{rectangle({0.0, 0.0}, {1.0, 1.0}, false, "a"), rectangle({1.0, 0.0}, {2.0, 1.0}, false, "b")}}, 0.1);
  ASSERT_EQ(joined.loops.size(), 1u);
  EXPECT_EQ(joined.loops[0].size(), 4u);
  EXPECT_DOUBLE_EQ(domain_area(joined), 2.0);
  // A polygon given with a vertex halfway along a side.
  const DomainBoundary square =
      domain_boundary(Domain{{polygon({{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}, false, "p")}}, 0.1);
  ASSERT_EQ(square.loops.size(), 1u);
  EXPECT_EQ(square.loops[0].size(), 4u);
}

TEST(DomainBoundary, ADomainMayFallApartIntoPieces) {
  // Two rectangles apart: two outer loops, the lower-left one first.
  const DomainBoundary two = domain_boundary(
      Domain{{rectangle({2.0, 0.0}, {3.0, 1.0}, false, "a"), rectangle({0.0, 0.0}, {1.0, 1.0}, false, "b")}}, 0.1);
  ASSERT_EQ(two.loops.size(), 2u);
  EXPECT_EQ(two.loops[0][0].x, 0.0);
  EXPECT_EQ(two.loops[1][0].x, 2.0);
  EXPECT_GT(signed_area(two.loops[0]), 0.0);
  EXPECT_GT(signed_area(two.loops[1]), 0.0);
  EXPECT_DOUBLE_EQ(domain_area(two), 2.0);
  EXPECT_FALSE(domain_contains(two, {1.5, 0.5}));

  // A notch through the whole beam, wider than needed: two halves.
  const DomainBoundary halves = domain_boundary(
      Domain{{rectangle({0.0, 0.0}, {0.2, 0.05}, false, "beam"), notch({0.1, -0.01}, {0.1, 0.06}, 0.002, "cut")}},
      0.004);
  EXPECT_EQ(halves.loops.size(), 2u);
  EXPECT_NEAR(domain_area(halves), 0.2 * 0.05 - 0.002 * 0.05, 1e-15);

  // Two squares that share a corner: the boundary passes the corner twice
  // (CGAL 5.5 makes it one loop of 8 vertices; two loops would do as well).
  const DomainBoundary pinched = domain_boundary(
      Domain{{rectangle({0.0, 0.0}, {1.0, 1.0}, false, "a"), rectangle({1.0, 1.0}, {2.0, 2.0}, false, "b")}}, 0.1);
  std::size_t vertices = 0, at_the_corner = 0;
  for (const auto& loop : pinched.loops) {
    vertices += loop.size();
    for (const Vec2 v : loop) at_the_corner += v.x == 1.0 && v.y == 1.0;
  }
  EXPECT_EQ(vertices, 8u);
  EXPECT_EQ(at_the_corner, 2u);
  EXPECT_DOUBLE_EQ(domain_area(pinched), 2.0);
  EXPECT_FALSE(domain_contains(pinched, {1.5, 0.5}));
  EXPECT_TRUE(domain_contains(pinched, {1.5, 1.5}));

  // An island inside a hole: outer loop, hole, then the island (counter-clockwise).
  const DomainBoundary island =
      domain_boundary(Domain{{rectangle({0.0, 0.0}, {1.0, 1.0}, false, "plate"), disc({0.5, 0.5}, 0.3, true, "hole"),
                              rectangle({0.45, 0.45}, {0.55, 0.55}, false, "island")}},
                      0.05);
  ASSERT_EQ(island.loops.size(), 3u);
  EXPECT_TRUE(domain_contains(island, {0.5, 0.5}));
  EXPECT_FALSE(domain_contains(island, {0.5, 0.7}));
  EXPECT_TRUE(domain_contains(island, {0.5, 0.9}));
  const double expected = 1.0 - inscribed_polygon_area(0.3, disc_polygon_sides(0.3, 0.05)) + 0.01;
  EXPECT_NEAR(domain_area(island), expected, 1e-12);
}

TEST(DomainLocator, AgreesWithTheEvenOddRuleOverEveryEdge) {
  // Slabs only narrow the edges read: the answer is the brute force's.
  for (const Domain& d : {kPlateWithHole, kBrazilianDisc, kNotchedBeam, kLShape}) {
    const DomainBoundary b = domain_boundary(d, 0.004);
    const DomainLocator locator(b);
    const Vec2 lo = locator.lower_left(), hi = locator.upper_right();
    std::uint64_t state = 12345;
    auto uniform = [&] {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    for (int k = 0; k < 20000; ++k) {
      const Vec2 p{lo.x - 0.01 + (hi.x - lo.x + 0.02) * uniform(), lo.y - 0.01 + (hi.y - lo.y + 0.02) * uniform()};
      const bool inside = locator.locate(p, 0.0) != DomainLocator::Where::outside;
      EXPECT_EQ(inside, inside_brute_force(b, p)) << p.x << ", " << p.y;
    }
  }
}

TEST(DomainBoundary, RefusesBadPartsNamingThePartAndTheRule) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto plate = rectangle({0.0, 0.0}, {0.2, 0.1}, false, "domain.parts[0]");
  auto refuses = [](const Domain& d, const std::string& part, const std::string& rule) {
    const std::string m = message_of(d);
    EXPECT_NE(m.find(part), std::string::npos) << m;
    EXPECT_NE(m.find(rule), std::string::npos) << m;
  };
  refuses(Domain{}, "domain", "no parts");
  refuses(Domain{{rectangle({0.0, 0.0}, {1.0, 1.0}, true, "domain.parts[0]")}}, "domain.parts[0]",
          "the first part must add");
  // Polygons.
  refuses(Domain{{polygon({{0.0, 0.0}, {1.0, 0.0}}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "at least 3 vertices, got 2");
  refuses(Domain{{plate, polygon({{0.0, 0.0}, {0.1, 0.1}, {0.1, 0.0}, {0.0, 0.1}}, true, "domain.parts[1]")}},
          "domain.parts[1]", "not simple");  // a bow tie
  refuses(Domain{{polygon({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}}, false, "domain.parts[0]")}},
          "domain.parts[0]", "not simple");  // a vertex repeated
  {
    const std::string m = message_of(Domain{{polygon({{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}}, false, "flat")}});
    EXPECT_NE(m.find("flat: "), std::string::npos) << m;
    EXPECT_TRUE(m.find("zero area") != std::string::npos || m.find("not simple") != std::string::npos) << m;
  }
  refuses(Domain{{polygon({{0.0, 0.0}, {nan, 0.0}, {0.0, 1.0}}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "vertices[1] must be finite");
  // Coordinates beyond CGAL's interval filters (fuzzing: a triangle of 1e150 m tripped its assertions).
  refuses(Domain{{polygon({{0.0, 0.0}, {1e150, 0.0}, {0.0, 1e150}}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "vertices[1] must lie within 1e50 m of the origin, got (1e+150, 0)");
  refuses(Domain{{plate, disc({0.1, 0.05}, 1e51, true, "domain.parts[1]")}}, "domain.parts[1]",
          "disc radius must be at most 1e50 m");
  EXPECT_EQ(message_of(Domain{{polygon({{0.0, 0.0}, {1e50, 0.0}, {0.0, 1e50}})}}, 1e49), "(no exception)");
  // Rectangles.
  refuses(Domain{{rectangle({0.0, 0.0}, {inf, 1.0}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "max must be finite");
  refuses(Domain{{rectangle({0.0, 0.0}, {1.0, 0.0}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "min must be below its max");
  refuses(Domain{{rectangle({1.0, 0.0}, {0.0, 1.0}, false, "domain.parts[0]")}}, "domain.parts[0]",
          "min must be below its max");
  // Discs and notches.
  for (const double bad : {0.0, -0.01, nan, inf}) {
    refuses(Domain{{plate, disc({0.1, 0.05}, bad, true, "domain.parts[1]")}}, "domain.parts[1]",
            "disc radius must be finite and > 0");
    refuses(Domain{{plate, notch({0.1, 0.0}, {0.1, 0.05}, bad, "domain.parts[1]")}}, "domain.parts[1]",
            "notch width must be finite and > 0");
  }
  refuses(Domain{{plate, disc({nan, 0.05}, 0.01, true, "domain.parts[1]")}}, "domain.parts[1]",
          "centre must be finite");
  refuses(Domain{{plate, notch({0.1, 0.0}, {0.1, 0.0}, 0.002, "domain.parts[1]")}}, "domain.parts[1]", "zero length");
  refuses(Domain{{plate, notch({0.1, 0.0}, {0.1, inf}, 0.002, "domain.parts[1]")}}, "domain.parts[1]",
          "to must be finite");
  // Cuts that do nothing or everything.
  refuses(Domain{{plate, disc({0.1, 0.05}, 0.01, true, "domain.parts[1]"),
                  disc({0.5, 0.5}, 0.01, true, "domain.parts[2]")}},
          "domain.parts[2] (cut)", "lies outside the domain");
  refuses(Domain{{plate, rectangle({0.2, 0.0}, {0.3, 0.1}, true, "domain.parts[1]")}}, "domain.parts[1] (cut)",
          "lies outside the domain");  // it only touches the plate's side
  refuses(Domain{{plate, rectangle({-1.0, -1.0}, {1.0, 1.0}, true, "domain.parts[1]")}}, "domain.parts[1] (cut)",
          "the domain is empty");
  refuses(Domain{{plate, notch({-0.1, 0.05}, {0.3, 0.05}, 1.0, "domain.parts[1]")}}, "domain.parts[1] (cut)",
          "the domain is empty");  // a notch wider than the plate
  // A part without a name is named by its place.
  refuses(Domain{{plate, disc({0.1, 0.05}, -1.0, true, "")}}, "domain.parts[1]", "disc radius");
  // The spacing, and a disc too fine for it.
  EXPECT_NE(message_of(kBrazilianDisc, 0.0).find("spacing must be finite and > 0"), std::string::npos);
  EXPECT_NE(message_of(kBrazilianDisc, nan).find("spacing must be finite and > 0"), std::string::npos);
  EXPECT_NE(message_of(kBrazilianDisc, 1e-9).find("at most 2^24"), std::string::npos);
}

// A cut disc is cut as its polygon's part near the domain (domain.cpp,
// cut_disc_polygon): the same domain, bitwise, as the whole polygon, which a
// polygon part of the same vertices still cuts in full.
TEST(DomainBoundary, ACutDiscLeavesWhatItsWholePolygonLeaves) {
  const double spacing = 0.002;
  struct Cut {
    Vec2 centre;
    double radius;
  };
  const Cut cuts[] = {
      {{0.02, 0.01}, 0.004},       // a hole inside the plate
      {{0.02, -1.0}, 1.005},       // a curved bottom edge: 3142 sides, 30 of them near the plate
      {{0.05, 0.03}, 0.02},        // the upper right corner, the plate's corner inside the disc
      {{-0.5, 0.01}, 0.5 + 0.01},  // through the left part of the plate, top to bottom
      {{0.02, 0.01}, 0.0215},      // all but the plate's four corners
  };
  for (const Cut& c : cuts) {
    const std::size_t sides = disc_polygon_sides(c.radius, spacing);
    const Domain as_disc{{rectangle({0.0, 0.0}, {0.04, 0.02}), disc(c.centre, c.radius, true)}};
    const Domain as_polygon{
        {rectangle({0.0, 0.0}, {0.04, 0.02}), polygon(disc_polygon(c.centre, c.radius, sides), true)}};
    const DomainBoundary a = domain_boundary(as_disc, spacing), b = domain_boundary(as_polygon, spacing);
    ASSERT_EQ(a.loops.size(), b.loops.size()) << c.radius;
    for (std::size_t l = 0; l < a.loops.size(); ++l) {
      ASSERT_EQ(a.loops[l].size(), b.loops[l].size()) << c.radius << " loop " << l;
      for (std::size_t k = 0; k < a.loops[l].size(); ++k) {
        EXPECT_EQ(a.loops[l][k].x, b.loops[l][k].x) << c.radius << " loop " << l << " vertex " << k;
        EXPECT_EQ(a.loops[l][k].y, b.loops[l][k].y) << c.radius << " loop " << l << " vertex " << k;
      }
    }
  }
}

// A disc of 2^24 sides cut from a small plate takes its few sides near the
// plate, not the 27 GB and minutes of cutting them all (found by fuzzing the
// case loader: tests/fuzz/regressions/oom-cut-disc-huge-radius.toml).
TEST(DomainBoundary, AHugeCutDiscCostsOnlyItsSidesNearTheDomain) {
  const double spacing = 0.002, radius = 5340.005;  // 16776664 sides, just under 2^24
  ASSERT_GT(disc_polygon_sides(radius, spacing), 16000000u);
  const Domain domain{{rectangle({0.0, 0.0}, {0.04, 0.02}), disc({0.02, -5340.0}, radius, true)}};
  const DomainBoundary b = domain_boundary(domain, spacing);
  ASSERT_EQ(b.loops.size(), 1u);
  double lowest = 1.0;
  for (const Vec2 v : b.loops[0]) lowest = std::min(lowest, v.y);
  EXPECT_NEAR(lowest, 0.005 - 0.02 * 0.02 / (2 * radius), 1e-9);  // the arc's ends at x = 0 and 0.04
  EXPECT_LT(b.loops[0].size(), 40u);
  // A disc that holds the whole plate leaves nothing; one far off removes nothing.
  EXPECT_NE(message_of({{rectangle({0.0, 0.0}, {0.04, 0.02}), disc({0.02, 0.01}, 5000.0, true, "big")}}, spacing)
                .find("big (cut) leaves nothing"),
            std::string::npos);
  EXPECT_NE(message_of({{rectangle({0.0, 0.0}, {0.04, 0.02}), disc({0.02, -5340.0}, 5339.99, true, "far")}}, spacing)
                .find("far (cut) lies outside the domain"),
            std::string::npos);
}
