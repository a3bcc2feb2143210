// What one MPI rank holds of a lattice larger than a machine: a range of
// the lattice's rows built alone (build_hex_lattice_rows), the bands of the
// whole lattice cut to it without building the whole (band_schedule_of_rows),
// and the window of a model (model_window). Each must be the restriction of
// the whole, bit for bit: a rank built this way steps its particles exactly
// as one process holding everything does.
#include <gtest/gtest.h>

#include "latdem/dem/model_window.hpp"
#include "latdem/dem/stability.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/same_model.hpp"

using namespace latdem;
using test::expect_same;
using test::expect_same_model;
using test::expect_same_schedule;
using test::same_bits;

namespace {

/// Plates with an even and an odd number of rows and of subdivisions.
std::vector<LatticeGeometry> plates() {
  return {lattice_geometry_from_subdivisions(0.2, 0.1, 20), lattice_geometry_from_subdivisions(0.13, 0.17, 13),
          lattice_geometry_from_subdivisions(0.05, 0.3, 5)};
}

}  // namespace

TEST(LatticeRows, AreTheWholeLatticesRowsWithTheirSpringsAndTriangles) {
  for (const LatticeGeometry& g : plates()) {
    const HexLattice whole = build_hex_lattice(g);
    for (auto [first, end] : {std::pair{0, g.rows}, std::pair{0, 3}, std::pair{1, 4}, std::pair{4, g.rows},
                              std::pair{g.rows / 2, g.rows / 2 + 5}}) {
      SCOPED_TRACE(testing::Message() << g.rows << " rows, rows [" << first << ", " << end << ")");
      const HexLattice part = build_hex_lattice_rows(g, first, end);
      const NodeId offset = whole.row_start[first];
      ASSERT_EQ(part.node_count(), whole.row_start[end] - offset);
      EXPECT_EQ(part.first_row, first);
      EXPECT_EQ(part.whole(), first == 0 && end == g.rows);
      for (std::size_t n = 0; n < part.node_count(); ++n) {
        ASSERT_TRUE(same_bits(part.position[n], whole.position[n + offset])) << "node " << n;
        ASSERT_EQ(part.row_of[n], whole.row_of[n + offset]);
      }
      // The whole's springs among these rows, in its order; likewise triangles.
      const auto held = [&](NodeId n) { return n >= offset && n < whole.row_start[end]; };
      std::vector<NodeId> springs;
      for (std::size_t e = 0; e < whole.spring_count(); ++e) {
        if (!held(whole.spring_i[e]) || !held(whole.spring_j[e])) continue;
        springs.push_back(whole.spring_i[e] - offset);
        springs.push_back(whole.spring_j[e] - offset);
      }
      std::vector<NodeId> part_springs;
      for (std::size_t e = 0; e < part.spring_count(); ++e) {
        part_springs.push_back(part.spring_i[e]);
        part_springs.push_back(part.spring_j[e]);
      }
      std::vector<NodeId> whole_triangles;
      for (std::size_t t = 0; t < whole.triangle_count(); ++t) {
        const NodeId* v = &whole.triangle_nodes[3 * t];
        if (held(v[0]) && held(v[1]) && held(v[2]))
          for (int k = 0; k < 3; ++k) whole_triangles.push_back(v[k] - offset);
      }
      expect_same(part_springs, springs, "springs");
      expect_same(part.triangle_nodes, whole_triangles, "triangles");
    }
  }
}

TEST(BandScheduleOfRows, IsTheWholeLatticesScheduleWithoutBuildingIt) {
  for (const LatticeGeometry& g : plates()) {
    const HexLattice whole = build_hex_lattice(g);
    for (int rows_per_band : {2, 3, 4, 7}) {
      SCOPED_TRACE(testing::Message() << g.rows << " rows, " << rows_per_band << " per band");
      expect_same_schedule(band_schedule_of_rows(g, rows_per_band, 0, g.rows),
                           band_schedule(whole, whole, rows_per_band));
    }
  }
}

// A rank's window: its slab's rows and one row of each neighbour's. Built
// from the rows of the window and one more on each side (so that the
// window's edge rows have all their triangles: masses and a free edge's
// K / 2 are the whole's), it is the whole model's window, bit for bit:
// every model, both boundary treatments, every slab of the bands.
TEST(ModelWindow, BuiltFromARangeOfRowsIsTheWholeModelsWindow) {
  const LatticeGeometry g = lattice_geometry_from_subdivisions(0.2, 0.17, 20);
  for (const SpringModel model :
       {SpringModel::k1, SpringModel::normal_shear, SpringModel::central_area, SpringModel::triangle_springs}) {
    for (const BoundaryTreatment boundary : {BoundaryTreatment::paper, BoundaryTreatment::consistent}) {
      const LatticeModelOptions options{model, Kinematics::small, boundary, 6};
      const Material material = test::paper_material(model == SpringModel::normal_shear ? 0.2 : 0.33);
      const HexLattice lattice = build_hex_lattice(g);
      const LatticeModel whole = build_lattice_model(lattice, material, options);
      const std::vector<int> first_rows = band_first_rows(g.rows, rows_per_band_for(g.rows, 6));
      const std::size_t bands = first_rows.size() - 1;
      ASSERT_GE(bands, 4u);
      for (std::size_t b0 = 0; b0 < bands; ++b0) {
        for (std::size_t b1 = b0 + 1; b1 <= bands; ++b1) {
          SCOPED_TRACE(testing::Message() << spring_model_name(model) << ", bands [" << b0 << ", " << b1 << ")");
          const int first = std::max(0, first_rows[b0] - 1), end = std::min(g.rows, first_rows[b1] + 1);
          const LatticeModel from_whole = model_window(whole, lattice.row_start[first], lattice.row_start[end]);
          const int built_first = std::max(0, first - 1), built_end = std::min(g.rows, end + 1);
          const HexLattice rows = build_hex_lattice_rows(g, built_first, built_end);
          const LatticeModel built = build_lattice_model(rows, material, options);
          const NodeId begin = rows.row_start[first - built_first], stop = rows.row_start[end - built_first];
          expect_same_model(model_window(built, begin, stop), from_whole);
        }
      }
    }
  }
}

TEST(ModelWindow, KeepsCapacitiesAndNamesWhatItKept) {
  LatticeModel whole = build_lattice_model(test::small_lattice(8, 9), test::paper_material(), {});
  for (std::size_t e = 0; e < whole.springs.size(); ++e) whole.springs.capacity.push_back(1.0 + static_cast<double>(e));
  ModelWindow ids;
  const LatticeModel w = model_window(whole, 20, 50, &ids);
  EXPECT_EQ(ids.node_begin, 20u);
  ASSERT_EQ(ids.springs.size(), w.springs.size());
  for (std::size_t e = 0; e < w.springs.size(); ++e) {
    const SpringId global = ids.springs[e];
    EXPECT_EQ(w.springs.node_i[e] + 20, whole.springs.node_i[global]);
    EXPECT_EQ(w.springs.node_j[e] + 20, whole.springs.node_j[global]);
    EXPECT_EQ(w.springs.capacity[e], whole.springs.capacity[global]);
  }
  EXPECT_THROW(model_window(whole, 30, 30), std::invalid_argument);
  EXPECT_THROW(model_window(whole, 0, static_cast<NodeId>(whole.node_count()) + 1), std::invalid_argument);
}

// The explicit step's bound taken by each rank over its own particles of
// its window: the largest of those is the whole lattice's bound exactly, so
// dt = "auto" gives every rank the dt one process would.
TEST(ModelWindow, StabilityBoundOverEachRanksOwnParticlesIsTheWholeBound) {
  const LatticeGeometry g = lattice_geometry_from_subdivisions(0.2, 0.17, 20);
  for (const SpringModel model : {SpringModel::k2, SpringModel::triangle_springs}) {
    const LatticeModelOptions options{model, Kinematics::small, BoundaryTreatment::consistent, 4};
    const LatticeModel whole = build_lattice_model(build_hex_lattice(g), test::paper_material(), options);
    const std::vector<NodeId>& node_begin = whole.schedule.node_begin;
    double node = 0.0, element = 0.0;  // each bound's largest term over the ranks
    for (std::size_t b = 0; b + 1 < node_begin.size(); ++b) {
      // Band b's window: the band and the neighbouring bands (a superset of the halo).
      const NodeId begin = b > 0 ? node_begin[b - 1] : 0, end = node_begin[std::min(b + 2, node_begin.size() - 1)];
      const LatticeModel w = model_window(whole, begin, end);
      const NodeId own_begin = node_begin[b] - begin, own_end = node_begin[b + 1] - begin;
      node = std::max(node, node_frequency_squared_bound(w, own_begin, own_end));
      element = std::max(element, triangle_element_frequency_squared_bound(w, own_begin, own_end));
    }
    EXPECT_TRUE(same_bits(std::min(node, element), max_frequency_squared_bound(whole))) << spring_model_name(model);
  }
}
