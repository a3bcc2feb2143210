// The holed plate known row by row (hex_plate.hpp): the numbering the case
// build gives (build_hex_lattice, then without_nodes per hole) without
// building the whole lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/lattice/hex_plate.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "latdem/lattice/node_set.hpp"

using namespace latdem;

namespace {

LatticeGeometry plate_geometry(int nx, int rows) {
  const double length = 0.01 * nx;
  const double spacing = length / nx;
  return LatticeGeometry{length, (rows - 1) * spacing * 0.8660254037844386, spacing, nx, rows};
}

/// The case build: the whole lattice, each hole's particles removed in turn.
struct Reference {
  HexLattice lattice;
  std::vector<std::uint64_t> removed;  ///< per hole
};

Reference reference(const LatticeGeometry& g, const std::vector<CircularHole>& holes) {
  Reference ref{build_hex_lattice(g), {}};
  for (const CircularHole& hole : holes) {
    const NodeSet removed = nodes_in_circle(ref.lattice, hole.centre, hole.radius, ref.lattice.geometry.spacing);
    ref.removed.push_back(removed.size());
    if (!removed.empty()) ref.lattice = without_nodes(ref.lattice, removed);
  }
  return ref;
}

struct PlateCase {
  std::string name;
  LatticeGeometry geometry;
  std::vector<CircularHole> holes;
};

Vec2 at(const LatticeGeometry& g, int row, int k) {
  return hex_node_position(g, row, k);
}

/// The hole sets of the brief on one geometry.
std::vector<PlateCase> hole_cases(const LatticeGeometry& g) {
  const double L = g.spacing, W = g.length;
  const double top = at(g, g.rows - 1, 0).y, mid = 0.5 * top;
  const double pitch = at(g, 1, 0).y;
  // The centroid of a lattice triangle: no particle within 0.3 L of it.
  const Vec2 centroid = (1.0 / 3.0) * (at(g, 2, 3) + at(g, 2, 4) + at(g, 3, 3));
  const CircularHole interior{{0.5 * W, mid}, 2.5 * L};  // the paper's
  const CircularHole nothing{centroid, 0.3 * L};
  const CircularHole corner{{W, top}, 2.2 * L};
  // Radius reaching the far ends of the rows within `dy` of a centre at x = W/2.
  const auto spanning = [&](double dy) { return std::sqrt(0.25 * W * W + dy * dy) + 1e-6 * L; };
  const std::string name = std::to_string(g.subdivisions) + "x" + std::to_string(g.rows) + " ";
  return {
      {name + "no hole", g, {}},
      {name + "interior", g, {interior}},
      {name + "bottom edge", g, {{{W / 3, 0.0}, 1.7 * L}}},
      {name + "cutting the top row", g, {{{0.6 * W, top + 0.3 * L}, 1.1 * L}}},
      {name + "centred on a top-row node, radius exactly L", g, {{at(g, g.rows - 1, 3), L}}},
      {name + "corners", g, {{{0.0, 0.0}, 1.5 * L}, corner}},
      {name + "overlapping", g, {{{0.5 * W, mid}, 2.0 * L}, {{0.5 * W + 1.5 * L, mid + 0.4 * L}, 2.0 * L}}},
      {name + "removing nothing", g, {nothing, {{-5 * L, mid}, 2.0 * L}}},
      {name + "removing nothing between two", g, {interior, nothing, corner}},
      {name + "emptying middle rows", g, {{{0.5 * W, mid}, spanning(1.2 * L)}}},
      {name + "emptying the bottom rows", g, {{{0.5 * W, -2.0 * L}, spanning(2.0 * L + pitch)}}},
      {name + "emptying the top rows", g, {{{0.5 * W, top + 2.0 * L}, spanning(2.0 * L + pitch)}, interior}},
      {name + "removing everything", g, {interior, {{0.5 * W, mid}, 100.0 * W}}},
  };
}

std::vector<PlateCase> all_cases() {
  std::vector<PlateCase> cases;
  for (const auto& [nx, rows] :
       {std::pair{10, 9}, std::pair{11, 12}, std::pair{24, 15}, std::pair{11, 9}, std::pair{10, 12}}) {
    for (PlateCase& c : hole_cases(plate_geometry(nx, rows))) cases.push_back(std::move(c));
  }
  return cases;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

int row_of_triangle(const HexLattice& lat, std::size_t t) {
  const NodeId* v = &lat.triangle_nodes[3 * t];
  return std::min({lat.row_of[v[0]], lat.row_of[v[1]], lat.row_of[v[2]]});
}

/// The reference's first spring / triangle of each row 0..rows.
std::vector<std::uint64_t> spring_begins(const HexLattice& lat) {
  std::vector<std::uint64_t> begin(static_cast<std::size_t>(lat.geometry.rows) + 1, 0);
  for (std::size_t e = 0; e < lat.spring_count(); ++e)
    for (int r = lat.row_of[lat.spring_i[e]] + 1; r <= lat.geometry.rows; ++r) ++begin[static_cast<std::size_t>(r)];
  return begin;
}
std::vector<std::uint64_t> triangle_begins(const HexLattice& lat) {
  std::vector<std::uint64_t> begin(static_cast<std::size_t>(lat.geometry.rows) + 1, 0);
  for (std::size_t t = 0; t < lat.triangle_count(); ++t)
    for (int r = row_of_triangle(lat, t) + 1; r <= lat.geometry.rows; ++r) ++begin[static_cast<std::size_t>(r)];
  return begin;
}

std::vector<std::uint64_t> row_node_begins(const HexPlate& plate) {
  std::vector<std::uint64_t> begin;
  for (int r = 0; r <= plate.geometry().rows; ++r) begin.push_back(plate.row_node_begin(r));
  return begin;
}

}  // namespace

TEST(HexPlate, RowBeginsAndCountsAreTheWholeHoledLattices) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const HexLattice ref = reference(c.geometry, c.holes).lattice;
    const std::vector<std::uint64_t> springs = spring_begins(ref), triangles = triangle_begins(ref);
    std::vector<std::uint64_t> nodes(ref.row_start.begin(), ref.row_start.end());
    std::vector<std::uint64_t> plate_springs, plate_triangles;
    for (int r = 0; r <= c.geometry.rows; ++r) {
      plate_springs.push_back(plate.row_spring_begin(r));
      plate_triangles.push_back(plate.row_triangle_begin(r));
    }
    EXPECT_EQ(row_node_begins(plate), nodes);
    EXPECT_EQ(plate_springs, springs);
    EXPECT_EQ(plate_triangles, triangles);
    const LatticeCounts counts = plate.counts();
    EXPECT_EQ(counts.nodes, ref.node_count());
    EXPECT_EQ(counts.springs, ref.spring_count());
    EXPECT_EQ(counts.triangles, ref.triangle_count());
  }
}

TEST(HexPlate, RowCountsSumToTheCountsAndDescribeEveryRangeOfRows) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const int rows = c.geometry.rows;
    HexRowCounts sum;
    for (int r = 0; r < rows; ++r) {
      const HexRowCounts row = plate.row_counts(r, r + 1 < rows);
      sum.nodes += row.nodes;
      sum.springs += row.springs;
      sum.triangles += row.triangles;
    }
    const LatticeCounts counts = plate.counts();
    EXPECT_EQ(sum.nodes, counts.nodes);
    EXPECT_EQ(sum.springs, counts.springs);
    EXPECT_EQ(sum.triangles, counts.triangles);

    for (int a = 0; a < rows; ++a) {
      for (int b = a + 1; b <= rows; ++b) {
        const HexLattice part = plate.rows(a, b);
        std::vector<HexRowCounts> held(static_cast<std::size_t>(b - a));
        for (std::size_t n = 0; n < part.node_count(); ++n) ++held[static_cast<std::size_t>(part.row_of[n] - a)].nodes;
        for (std::size_t e = 0; e < part.spring_count(); ++e)
          ++held[static_cast<std::size_t>(part.row_of[part.spring_i[e]] - a)].springs;
        for (std::size_t t = 0; t < part.triangle_count(); ++t)
          ++held[static_cast<std::size_t>(row_of_triangle(part, t) - a)].triangles;
        for (int r = a; r < b; ++r) {
          const HexRowCounts want = plate.row_counts(r, r + 1 < b), got = held[static_cast<std::size_t>(r - a)];
          EXPECT_EQ(got.nodes, want.nodes) << "rows [" << a << ", " << b << ") row " << r;
          EXPECT_EQ(got.springs, want.springs) << "rows [" << a << ", " << b << ") row " << r;
          EXPECT_EQ(got.triangles, want.triangles) << "rows [" << a << ", " << b << ") row " << r;
        }
      }
    }
  }
}

TEST(HexPlate, RowsOfAnyRangeAreTheWholeHoledLatticesRestriction) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const HexLattice ref = reference(c.geometry, c.holes).lattice;
    const int rows = c.geometry.rows;
    for (int a = 0; a < rows; ++a) {
      for (int b = a + 1; b <= rows; ++b) {
        SCOPED_TRACE("rows [" + std::to_string(a) + ", " + std::to_string(b) + ")");
        const HexLattice part = plate.rows(a, b);
        const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        const NodeId n0 = ref.row_start[ua];
        EXPECT_EQ(part.first_row, a);
        ASSERT_EQ(part.row_start.size(), ub - ua + 1);
        for (std::size_t k = 0; k < part.row_start.size(); ++k)
          EXPECT_EQ(part.row_start[k], ref.row_start[ua + k] - n0);
        ASSERT_EQ(part.node_count(), ref.row_start[ub] - n0);
        for (std::size_t k = 0; k < part.node_count(); ++k) {
          EXPECT_EQ(bits(part.position[k].x), bits(ref.position[n0 + k].x));
          EXPECT_EQ(bits(part.position[k].y), bits(ref.position[n0 + k].y));
          EXPECT_EQ(part.row_of[k], ref.row_of[n0 + k]);
        }
        // Springs: the reference's owned by rows [a, b) in order, less the
        // up-links of row b - 1 where row b is not held.
        const std::uint64_t s0 = plate.row_spring_begin(a);
        std::vector<std::uint64_t> want;
        for (std::uint64_t e = s0; e < plate.row_spring_begin(b); ++e)
          if (b == rows || ref.row_of[ref.spring_j[e]] < b) want.push_back(e);
        ASSERT_EQ(part.spring_count(), want.size());
        for (std::size_t k = 0; k < want.size(); ++k) {
          const std::uint64_t e = want[k];
          if (b == rows || part.row_of[part.spring_i[k]] < b - 1) EXPECT_EQ(e, s0 + k);
          EXPECT_EQ(part.spring_i[k] + n0, ref.spring_i[e]);
          EXPECT_EQ(part.spring_j[k] + n0, ref.spring_j[e]);
          // The triangles bordering it are all held where the rows they
          // lie between are: then it borders as many as in the whole.
          const int ri = part.row_of[part.spring_i[k]], rj = part.row_of[part.spring_j[k]];
          if (ri != rj || (ri - 1 >= a && ri + 1 < b)) EXPECT_EQ(part.spring_triangles[k], ref.spring_triangles[e]);
        }
        // Triangles: the reference's between rows r and r + 1 for a <= r < b - 1.
        const std::uint64_t t0 = plate.row_triangle_begin(a), t1 = plate.row_triangle_begin(b - 1);
        ASSERT_EQ(part.triangle_count(), t1 - t0);
        for (std::size_t k = 0; k < part.triangle_count(); ++k) {
          for (std::size_t v = 0; v < 3; ++v) {
            EXPECT_EQ(part.triangle_nodes[3 * k + v] + n0, ref.triangle_nodes[3 * (t0 + k) + v]);
            const SpringId mine = part.triangle_springs[3 * k + v], theirs = ref.triangle_springs[3 * (t0 + k) + v];
            EXPECT_EQ(part.spring_i[mine] + n0, ref.spring_i[theirs]);
            EXPECT_EQ(part.spring_j[mine] + n0, ref.spring_j[theirs]);
          }
        }
      }
    }
  }
}

TEST(HexPlate, NodePositionsSpringEndsAndTheirRowsAreTheWholeHoledLattices) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const HexLattice ref = reference(c.geometry, c.holes).lattice;
    for (NodeId n = 0; n < ref.node_count(); ++n) {
      const Vec2 x = plate.node_position(n);
      EXPECT_EQ(bits(x.x), bits(ref.position[n].x)) << "node " << n;
      EXPECT_EQ(bits(x.y), bits(ref.position[n].y)) << "node " << n;
      EXPECT_EQ(plate.row_of_node(n), ref.row_of[n]) << "node " << n;
    }
    for (std::size_t e = 0; e < ref.spring_count(); ++e) {
      const HexSpringEnds ends = plate.spring_ends(e);
      EXPECT_EQ(ends.i, ref.spring_i[e]) << "spring " << e;
      EXPECT_EQ(ends.j, ref.spring_j[e]) << "spring " << e;
      EXPECT_EQ(plate.row_of_spring(e), ref.row_of[ref.spring_i[e]]) << "spring " << e;
    }
  }
}

TEST(HexPlate, IdsRowsAndRangesOutsideTheLatticeThrow) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const LatticeCounts counts = plate.counts();
    const int rows = c.geometry.rows;
    for (const std::uint64_t past : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1} << 40}) {
      EXPECT_THROW((void)plate.row_of_node(counts.nodes + past), std::invalid_argument);
      EXPECT_THROW((void)plate.node_position(counts.nodes + past), std::invalid_argument);
      EXPECT_THROW((void)plate.row_of_spring(counts.springs + past), std::invalid_argument);
      EXPECT_THROW((void)plate.spring_ends(counts.springs + past), std::invalid_argument);
    }
    for (const int row : {-1, rows + 1}) {
      EXPECT_THROW((void)plate.row_node_begin(row), std::invalid_argument);
      EXPECT_THROW((void)plate.row_spring_begin(row), std::invalid_argument);
      EXPECT_THROW((void)plate.row_triangle_begin(row), std::invalid_argument);
    }
    EXPECT_THROW((void)plate.row_counts(-1, false), std::invalid_argument);
    EXPECT_THROW((void)plate.row_counts(rows, false), std::invalid_argument);
    EXPECT_THROW((void)plate.row_counts(rows - 1, true), std::invalid_argument);  // nothing above the top row
    EXPECT_THROW((void)plate.rows(-1, 2), std::invalid_argument);
    EXPECT_THROW((void)plate.rows(2, 2), std::invalid_argument);
    EXPECT_THROW((void)plate.rows(0, rows + 1), std::invalid_argument);
  }
}

TEST(HexPlate, EachHoleCountsWhatItTakesOfWhatTheHolesBeforeItLeft) {
  for (const PlateCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const HexPlate plate(c.geometry, c.holes);
    const std::vector<std::uint64_t> want = reference(c.geometry, c.holes).removed;
    const std::vector<std::uint64_t> got(plate.removed_by_hole().begin(), plate.removed_by_hole().end());
    EXPECT_EQ(got, want);
    ASSERT_EQ(plate.holes().size(), c.holes.size());
    const std::uint64_t total = std::accumulate(got.begin(), got.end(), std::uint64_t{0});
    EXPECT_EQ(plate.counts().nodes, lattice_counts(c.geometry).nodes - total);
  }
  // The second of two overlapping holes removes fewer than it would alone;
  // a hole that removes nothing counts 0, also between two that do.
  const LatticeGeometry g = plate_geometry(24, 15);
  std::vector<PlateCase> cases = hole_cases(g);
  const auto find = [&](const std::string& suffix) {
    return *std::find_if(cases.begin(), cases.end(), [&](const PlateCase& c) { return c.name.ends_with(suffix); });
  };
  const PlateCase overlapping = find("overlapping");
  const HexPlate both(g, overlapping.holes), second_alone(g, {overlapping.holes[1]});
  ASSERT_EQ(both.removed_by_hole().size(), 2u);
  EXPECT_GT(both.removed_by_hole()[1], 0u);
  EXPECT_LT(both.removed_by_hole()[1], second_alone.removed_by_hole()[0]);
  const HexPlate between(g, find("removing nothing between two").holes);
  ASSERT_EQ(between.removed_by_hole().size(), 3u);
  EXPECT_GT(between.removed_by_hole()[0], 0u);
  EXPECT_EQ(between.removed_by_hole()[1], 0u);
  EXPECT_GT(between.removed_by_hole()[2], 0u);
}

TEST(HexPlate, HolesThatRemoveNothingLeaveTheClosedFormNumbering) {
  for (const auto& [nx, rows] : {std::pair{10, 9}, std::pair{11, 12}}) {
    const LatticeGeometry g = plate_geometry(nx, rows);
    const double L = g.spacing;
    const Vec2 centroid = (1.0 / 3.0) * (at(g, 2, 3) + at(g, 2, 4) + at(g, 3, 3));
    const HexPlate plate(g, {{centroid, 0.3 * L}, {{-5 * L, 2 * L}, 2 * L}, {{0.0, 1e3 * L}, 10 * L}});
    EXPECT_EQ(std::vector<std::uint64_t>(plate.removed_by_hole().begin(), plate.removed_by_hole().end()),
              (std::vector<std::uint64_t>{0, 0, 0}));
    for (int r = 0; r <= rows; ++r) {
      EXPECT_EQ(plate.row_node_begin(r), hex_row_node_begin(g, r));
      EXPECT_EQ(plate.row_spring_begin(r), hex_row_spring_begin(g, r));
      EXPECT_EQ(plate.row_triangle_begin(r), hex_row_triangle_begin(g, r));
    }
    const LatticeCounts want = lattice_counts(g), got = plate.counts();
    EXPECT_EQ(got.nodes, want.nodes);
    EXPECT_EQ(got.springs, want.springs);
    EXPECT_EQ(got.triangles, want.triangles);
  }
}

TEST(HexPlate, RowsAHoleEmptiesStayWithNoNodes) {
  const LatticeGeometry g = plate_geometry(11, 12);
  for (const PlateCase& c : hole_cases(g)) {
    if (!c.name.ends_with("emptying middle rows") && !c.name.ends_with("emptying the bottom rows") &&
        !c.name.ends_with("emptying the top rows"))
      continue;
    SCOPED_TRACE(c.name);
    const HexPlate plate(g, c.holes);
    std::vector<int> empty;
    for (int r = 0; r < g.rows; ++r) {
      if (plate.row_counts(r, false).nodes == 0) {
        empty.push_back(r);
        EXPECT_EQ(plate.row_node_begin(r), plate.row_node_begin(r + 1));
        EXPECT_EQ(plate.row_spring_begin(r), plate.row_spring_begin(r + 1));
        EXPECT_EQ(plate.row_counts(r, r + 1 < g.rows).triangles, 0u);
      }
    }
    EXPECT_GE(empty.size(), 2u);
    const HexLattice part = plate.rows(0, g.rows);
    ASSERT_EQ(part.row_start.size(), static_cast<std::size_t>(g.rows) + 1);
    for (const int r : empty)
      EXPECT_EQ(part.row_start[static_cast<std::size_t>(r)], part.row_start[static_cast<std::size_t>(r) + 1]);
    // The row of a node / spring is the row that holds it, not an empty one sharing its begin.
    for (std::uint64_t n = 0; n < plate.counts().nodes; ++n)
      EXPECT_EQ(std::count(empty.begin(), empty.end(), plate.row_of_node(n)), 0);
  }
  // Everything removed: no nodes, no springs, no triangles, every row empty.
  const HexPlate none(g, {{{0.5 * g.length, 0.0}, 100.0 * g.length}});
  EXPECT_EQ(none.counts().nodes, 0u);
  EXPECT_EQ(none.counts().springs, 0u);
  EXPECT_EQ(none.counts().triangles, 0u);
  EXPECT_EQ(none.removed_by_hole()[0], lattice_counts(g).nodes);
  EXPECT_EQ(none.rows(3, 7).node_count(), 0u);
  EXPECT_EQ(none.rows(3, 7).row_start, (std::vector<NodeId>(5, 0)));
  EXPECT_THROW((void)none.row_of_node(0), std::invalid_argument);
}

TEST(HexPlate, ALargePlateIsCountedWithoutBuildingIt) {
  // 16 million particles: built whole it would take a few GiB; the plate
  // builds only the rows its hole reaches, two at a time.
  const LatticeGeometry g = plate_geometry(4000, 4000);
  const double L = g.spacing;
  const Vec2 centre{0.5 * g.length + 0.3 * L, at(g, 2000, 0).y + 0.2 * L};
  const HexPlate plate(g, {{centre, 10.0 * L}});
  const LatticeCounts whole = lattice_counts(g), counts = plate.counts();
  ASSERT_EQ(plate.removed_by_hole().size(), 1u);
  const std::uint64_t removed = plate.removed_by_hole()[0];
  EXPECT_EQ(counts.nodes, whole.nodes - removed);
  // About pi (10 L)^2 / (sqrt(3)/2 L^2) = 363 particles.
  EXPECT_GT(removed, 330u);
  EXPECT_LT(removed, 400u);

  // The band of rows around the hole, built and holed alone, loses what the
  // whole lattice does (its top row's up-links are far from the hole).
  const int lo = 1985, hi = 2015;  // the hole reaches rows 1988 to 2012
  const HexLattice band = build_hex_lattice_rows(g, lo, hi);
  const HexLattice holed = without_nodes(band, nodes_in_circle(band, centre, 10.0 * L, band.geometry.spacing));
  EXPECT_EQ(removed, band.node_count() - holed.node_count());
  EXPECT_EQ(counts.springs, whole.springs - (band.spring_count() - holed.spring_count()));
  EXPECT_EQ(counts.triangles, whole.triangles - (band.triangle_count() - holed.triangle_count()));
  const HexLattice rows = plate.rows(lo, hi);
  EXPECT_EQ(rows.node_count(), holed.node_count());
  EXPECT_EQ(rows.spring_i, holed.spring_i);
  EXPECT_EQ(rows.spring_j, holed.spring_j);
  for (std::size_t k = 0; k < holed.node_count(); k += 397) {
    const Vec2 x = plate.node_position(plate.row_node_begin(lo) + k);
    EXPECT_EQ(bits(x.x), bits(holed.position[k].x));
    EXPECT_EQ(bits(x.y), bits(holed.position[k].y));
  }
  // (Its top row's springs lack their up-links: numbered otherwise.)
  for (std::size_t e = 0; holed.spring_i[e] < holed.row_start[static_cast<std::size_t>(hi - lo - 1)]; e += 389) {
    const HexSpringEnds ends = plate.spring_ends(plate.row_spring_begin(lo) + e);
    EXPECT_EQ(ends.i, plate.row_node_begin(lo) + holed.spring_i[e]);
    EXPECT_EQ(ends.j, plate.row_node_begin(lo) + holed.spring_j[e]);
  }
  // Beyond the hole the closed form, shifted by what it removed.
  const HexSpringEnds last = plate.spring_ends(counts.springs - 1),
                      closed = hex_spring_ends(g, g.rows - 1, whole.springs - 1 - hex_row_spring_begin(g, g.rows - 1));
  EXPECT_EQ(last.i, closed.i - removed);
  EXPECT_EQ(last.j, closed.j - removed);
  EXPECT_EQ(plate.row_of_node(counts.nodes - 1), g.rows - 1);
}

TEST(HexPlate, RefusesTheGeometriesBuildHexLatticeRefuses) {
  EXPECT_THROW(HexPlate(plate_geometry(1, 9), {}), std::invalid_argument);
  EXPECT_THROW(HexPlate(plate_geometry(10, 1), {}), std::invalid_argument);
  EXPECT_NO_THROW(HexPlate(plate_geometry(2, 2), {}));
}
