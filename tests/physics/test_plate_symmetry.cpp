// The Section 4 plate is mirror symmetric about its long axis (37 rows: row r
// mirrors row 36 - r), and so are its walls and loading: the response must be
// too, ux(x, y) = ux(x, B' - y) and uy(x, y) = -uy(x, B' - y), for the whole run.
#include <gtest/gtest.h>

#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

void expect_mirror_symmetric_response(const std::vector<std::string>& overrides, std::int64_t steps) {
  const io::CaseSpec spec = io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml", overrides);
  io::BuiltCase built = io::build_case(spec);
  const HexRows& hex = *built.hex_rows;
  const int rows = hex.geometry.rows;
  ASSERT_EQ(rows % 2, 1) << "an even row count is not mirror symmetric";
  Simulation sim(std::move(built.setup));
  double worst = 0.0, largest = 0.0;
  for (std::int64_t s = 1; s <= steps; ++s) {
    sim.step();
    if (s % 1000 != 0 && s != steps) continue;
    const auto u = sim.displacement();
    for (int r = 0; r < rows / 2; ++r) {
      const int mirror = rows - 1 - r;
      for (NodeId k = 0; k < hex.row_start[r + 1] - hex.row_start[r]; ++k) {
        const Vec2 a = u[hex.row_start[r] + k], b = u[hex.row_start[mirror] + k];
        worst = std::max({worst, std::abs(a.x - b.x), std::abs(a.y + b.y)});
        largest = std::max(largest, norm(a));
      }
    }
  }
  EXPECT_GT(largest, 1e-4);  // the plate did deform
  EXPECT_LT(worst, 1e-10 * largest);
}

}  // namespace

TEST(PlateSymmetry, SectionFourPlateRespondsSymmetricallyWithSmallKinematics) {
  expect_mirror_symmetric_response({}, 44069);
}

TEST(PlateSymmetry, SectionFourPlateRespondsSymmetricallyWithFiniteKinematics) {
  expect_mirror_symmetric_response({"springs.kinematics=finite"}, 44069);
}

TEST(PlateSymmetry, HoldsForTheNormalShearModelAndTheConsistentBoundary) {
  expect_mirror_symmetric_response({"springs.model=normal_shear", "material.poisson_ratio=0.25",
                                    "lattice.boundary=consistent", "lattice.subdivisions=63"},
                                   20000);
}
