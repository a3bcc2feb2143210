// The triangular lattice of docs/model.md section 1 and its node sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <set>
#include <stdexcept>

#include "latdem/lattice/node_set.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

TEST(HexLattice, SectionFourPlateHasThePapersParticleCountAndTheRegularSpringCount) {
  const auto g = lattice_geometry_from_subdivisions(0.400, 0.100, 126);
  EXPECT_DOUBLE_EQ(g.spacing, 0.4 / 126);
  EXPECT_EQ(g.rows, 37);  // 36 row spacings of 2.750 mm = 99.0 mm <= B
  const HexLattice lat = build_hex_lattice(g);
  EXPECT_EQ(lat.node_count(), 4681u);      // paper: 4681 particles, 9362 dof
  EXPECT_EQ(lat.spring_count(), 13716u);   // paper: 13717 ("slightly modified" boundary)
  EXPECT_EQ(lat.triangle_count(), 9036u);  // paper's ANSYS mesh: 9072
  const LatticeCounts c = lattice_counts(g);
  EXPECT_EQ(c.nodes, lat.node_count());
  EXPECT_EQ(c.springs, lat.spring_count());
  EXPECT_EQ(c.triangles, lat.triangle_count());
}

TEST(HexLattice, EveryRowSitsAtItsHeightWithOddRowsShiftedHalfASpacing) {
  const HexLattice lat = test::small_lattice(6, 5);
  const double L = lat.geometry.spacing;
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    const int row = lat.row_of[n];
    const auto k = static_cast<double>(n - lat.row_start[row]);
    EXPECT_NEAR(lat.position[n].y, row * L * std::sqrt(3.0) / 2, 1e-15);
    EXPECT_NEAR(lat.position[n].x, (row % 2 == 0 ? 0.0 : 0.5 * L) + k * L, 1e-15);
  }
  EXPECT_EQ(lat.row_start[1] - lat.row_start[0], 7u);  // even rows: nx + 1
  EXPECT_EQ(lat.row_start[2] - lat.row_start[1], 6u);  // odd rows: nx
}

TEST(HexLattice, EverySpringJoinsNearestNeighboursOnce) {
  const HexLattice lat = test::small_lattice(7, 6);
  const double L = lat.geometry.spacing;
  std::set<std::pair<NodeId, NodeId>> seen;
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    const NodeId i = lat.spring_i[e], j = lat.spring_j[e];
    EXPECT_LT(i, j);
    EXPECT_NEAR(norm(lat.position[j] - lat.position[i]), L, 1e-14);
    EXPECT_TRUE(seen.insert({i, j}).second);
  }
  // and no pair at distance L is missing
  std::size_t neighbour_pairs = 0;
  for (NodeId a = 0; a < lat.node_count(); ++a)
    for (NodeId b = a + 1; b < lat.node_count(); ++b)
      if (std::abs(norm(lat.position[b] - lat.position[a]) - L) < 1e-9 * L) ++neighbour_pairs;
  EXPECT_EQ(neighbour_pairs, lat.spring_count());
}

TEST(HexLattice, TrianglesAreCounterClockwiseEquilateralAndTileThePlate) {
  const HexLattice lat = test::small_lattice(5, 4);
  const double L = lat.geometry.spacing;
  double area = 0.0;
  for (std::size_t t = 0; t < lat.triangle_count(); ++t) {
    const Vec2 a = lat.position[lat.triangle_nodes[3 * t]];
    const Vec2 b = lat.position[lat.triangle_nodes[3 * t + 1]];
    const Vec2 c = lat.position[lat.triangle_nodes[3 * t + 2]];
    const double signed_area = 0.5 * cross(b - a, c - a);
    EXPECT_NEAR(signed_area, lattice_triangle_area(L), 1e-12 * L * L);
    area += signed_area;
  }
  // The lattice covers a trapezoid-edged strip: rows-1 bands of (nx - 1/2) L width.
  EXPECT_NEAR(area, 3 * (5 - 0.5) * L * L * std::sqrt(3.0) / 2, 1e-12);
}

TEST(HexLattice, SpringsOnTheFreeEdgesBorderOneTriangleInteriorSpringsTwo) {
  const HexLattice lat = test::small_lattice(6, 5);
  const double top = lat.position.back().y;
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    const Vec2 a = lat.position[lat.spring_i[e]], b = lat.position[lat.spring_j[e]];
    const bool horizontal_edge = a.y == b.y && (a.y == 0.0 || a.y == top);
    if (horizontal_edge) {
      EXPECT_EQ(lat.spring_triangles[e], 1) << e;
    }
  }
  // Euler: each triangle has 3 edges; interior edges are shared by 2.
  std::size_t sum = 0;
  for (auto k : lat.spring_triangles) {
    EXPECT_TRUE(k == 1 || k == 2);
    sum += k;
  }
  EXPECT_EQ(sum, 3 * lat.triangle_count());
}

TEST(NodeSets, EdgesHoldTheFirstAndLastNodeOfEveryRowAndTheFirstAndLastRow) {
  const HexLattice lat = test::small_lattice(6, 5);
  const NodeSet left = edge_nodes(lat, LatticeEdge::left);
  const NodeSet right = edge_nodes(lat, LatticeEdge::right);
  ASSERT_EQ(left.size(), 5u);
  ASSERT_EQ(right.size(), 5u);
  const double L = lat.geometry.spacing;
  for (std::size_t r = 0; r < 5; ++r) {
    EXPECT_NEAR(lat.position[left[r]].x, r % 2 == 0 ? 0.0 : 0.5 * L, 1e-15);
    EXPECT_NEAR(lat.position[right[r]].x, r % 2 == 0 ? 6 * L : 5.5 * L, 1e-15);
  }
  EXPECT_EQ(edge_nodes(lat, LatticeEdge::bottom).size(), 7u);
  const NodeSet top = edge_nodes(lat, LatticeEdge::top);
  EXPECT_EQ(top.size(), 7u);
  for (NodeId n : top) EXPECT_EQ(lat.row_of[n], 4);
}

TEST(NodeSets, BoxAndCircleSelectExactlyTheNodesInside) {
  const HexLattice lat = test::small_lattice(10, 9);
  const Vec2 c{0.05, 0.035};
  const double r = 0.021;
  const NodeSet circle = nodes_in_circle(lat, c, r, lat.geometry.spacing);
  const NodeSet box = nodes_in_box(lat, {0.02, 0.01}, {0.06, 0.03}, lat.geometry.spacing);
  for (NodeId n = 0; n < lat.node_count(); ++n) {
    const Vec2 p = lat.position[n];
    const bool in_circle = norm(p - c) <= r;
    const bool in_box = p.x >= 0.02 - 1e-12 && p.x <= 0.06 + 1e-12 && p.y >= 0.01 - 1e-12 && p.y <= 0.03 + 1e-12;
    EXPECT_EQ(std::binary_search(circle.begin(), circle.end(), n), in_circle) << n;
    EXPECT_EQ(std::binary_search(box.begin(), box.end(), n), in_box) << n;
  }
  EXPECT_FALSE(circle.empty());
  EXPECT_FALSE(box.empty());
}

TEST(NodeSets, ProbeEOfTheSectionFourPlateIsTheTopNodeAtMidLength) {
  const HexLattice lat = build_hex_lattice(lattice_geometry_from_subdivisions(0.4, 0.1, 126));
  const auto e = nearest_node(lat, edge_nodes(lat, LatticeEdge::top), {0.2, 0.1});
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(lat.position[*e].x, 0.2, 1e-15);
  EXPECT_EQ(lat.row_of[*e], 36);
  EXPECT_FALSE(nearest_node(lat, {}, {0.2, 0.1}).has_value());
}

TEST(HexLattice, GeometryRefusesCountsThatAreNotFiniteIntegersInRange) {
  // Each would be an out-of-range float-to-int cast (undefined behaviour)
  // if the geometry did not check it first.
  EXPECT_THROW(lattice_geometry_from_spacing(0.4, 0.1, 0.0), std::invalid_argument);     // H / L infinite
  EXPECT_THROW(lattice_geometry_from_spacing(0.4, 0.1, 1e-300), std::invalid_argument);  // nx beyond 2^30
  EXPECT_THROW(lattice_geometry_from_spacing(0.4, 0.1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(lattice_geometry_from_spacing(0.4, 0.1, 1.0), std::invalid_argument);     // nx = 0
  EXPECT_THROW(lattice_geometry_from_spacing(0.4, 1e300, 0.01), std::invalid_argument);  // rows beyond 2^30
  EXPECT_THROW(lattice_geometry_from_subdivisions(0.4, std::nan(""), 126), std::invalid_argument);
  const LatticeGeometry ok = lattice_geometry_from_spacing(0.4, 0.1, 0.4 / 126);
  EXPECT_EQ(ok.subdivisions, 126);
  EXPECT_EQ(ok.rows, 37);
}

TEST(NodeSets, TheBoundaryIsThePerimeterAndSegmentsPickPartsOfIt) {
  const HexLattice lat = test::small_lattice(8, 5);  // L = 10 mm
  std::set<NodeId> perimeter;
  for (const auto edge : {LatticeEdge::left, LatticeEdge::right, LatticeEdge::bottom, LatticeEdge::top})
    for (NodeId n : edge_nodes(lat, edge)) perimeter.insert(n);
  const NodeSet boundary = boundary_nodes(lat);
  EXPECT_EQ(std::set<NodeId>(boundary.begin(), boundary.end()), perimeter);
  // The first 30 mm of the bottom edge: its nodes at x = 0, 10, 20, 30 mm.
  const NodeSet part = boundary_nodes_on_segment(lat, {0.0, 0.0}, {0.03, 0.0}, 1e-9);
  EXPECT_EQ(part, (NodeSet{0, 1, 2, 3}));
  // Interior nodes are never on a boundary part, however wide the tolerance.
  const NodeSet wide = boundary_nodes_on_segment(lat, {0.0, 0.017}, {0.08, 0.017}, 0.02);
  for (NodeId n : wide) EXPECT_TRUE(perimeter.count(n)) << n;
}

TEST(NodeSets, AnArcPicksTheBoundaryNodesOnItsCircleWithinItsAngles) {
  // The plate's four corners lie on one circle about its centre (rows 0 and
  // 4 are both even rows): each quadrant's arc holds its corner alone, at
  // +-23.4 degrees from the x axis (atan(34.6 mm / 80 mm)).
  const HexLattice lat = test::small_lattice(8, 5);
  const Vec2 top_right = lat.position[lat.row_start[5] - 1];
  const Vec2 centre = 0.5 * (lat.position[0] + top_right);
  const double radius = norm(top_right - centre);
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, 0.0, 90.0, 1e-9), (NodeSet{lat.row_start[5] - 1}));
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, 180.0, 270.0, 1e-9), (NodeSet{0}));
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, 150.0, 160.0, 1e-9), (NodeSet{lat.row_start[4]}));
  EXPECT_TRUE(boundary_nodes_on_arc(lat, centre, radius, 30.0, 150.0, 1e-9).empty());
  // A range that wraps past 360 degrees: the bottom-right corner at -23.4.
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, 330.0, 340.0, 1e-9), (NodeSet{lat.row_start[1] - 1}));
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, -30.0, 30.0, 1e-9).size(), 2u);
  EXPECT_EQ(boundary_nodes_on_arc(lat, centre, radius, -10.0, 350.0, 1e-9).size(), 4u);  // a full turn
}

// What a rank holding one window knows of the rest: the whole lattice's
// numbering, from the geometry alone, is the built lattice's.
TEST(HexLattice, TheClosedFormNumberingIsTheBuiltLatticesForEveryNodeSpringAndTriangle) {
  for (const int nx : {2, 3, 6, 7}) {
    for (const int rows : {2, 3, 5, 6}) {
      LatticeGeometry g{1.0, 1.0, 1.0 / nx, nx, rows};
      const HexLattice lat = build_hex_lattice(g);
      for (int row = 0; row <= rows; ++row) {
        EXPECT_EQ(hex_row_node_begin(g, row), lat.row_start[static_cast<std::size_t>(row)]);
        // The first spring whose end i is in the row, the first triangle above it.
        std::uint64_t spring = 0, triangle = 0;
        while (spring < lat.spring_count() && lat.row_of[lat.spring_i[spring]] < row) ++spring;
        const auto lowest_row = [&](std::uint64_t t) {
          return std::min({lat.row_of[lat.triangle_nodes[3 * t]], lat.row_of[lat.triangle_nodes[3 * t + 1]],
                           lat.row_of[lat.triangle_nodes[3 * t + 2]]});
        };
        while (triangle < lat.triangle_count() && lowest_row(triangle) < row) ++triangle;
        EXPECT_EQ(hex_row_spring_begin(g, row), spring) << nx << " " << rows << " row " << row;
        EXPECT_EQ(hex_row_triangle_begin(g, row), triangle) << nx << " " << rows << " row " << row;
      }
      for (NodeId n = 0; n < lat.node_count(); ++n) {
        const int row = lat.row_of[n];
        const Vec2 x = hex_node_position(g, row, static_cast<int>(n - lat.row_start[static_cast<std::size_t>(row)]));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(x.x), std::bit_cast<std::uint64_t>(lat.position[n].x));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(x.y), std::bit_cast<std::uint64_t>(lat.position[n].y));
      }
      for (SpringId e = 0; e < lat.spring_count(); ++e) {
        const int row = lat.row_of[lat.spring_i[e]];
        const HexSpringEnds ends = hex_spring_ends(g, row, e - hex_row_spring_begin(g, row));
        EXPECT_EQ(ends.i, lat.spring_i[e]) << nx << " " << rows << " spring " << e;
        EXPECT_EQ(ends.j, lat.spring_j[e]) << nx << " " << rows << " spring " << e;
      }
      // Past a row's springs there is none.
      for (int row = 0; row < rows; ++row)
        EXPECT_THROW(hex_spring_ends(g, row, hex_row_spring_begin(g, row + 1) - hex_row_spring_begin(g, row)),
                     std::invalid_argument);
    }
  }
}
