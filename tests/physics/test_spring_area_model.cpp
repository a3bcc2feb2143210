// The central_area lattice (docs/theory.md): on the lattice's own triangles
// it is the linear-triangle FEM for every Poisson's ratio, and a broken
// spring takes the area terms of its two triangles with it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "latdem/dem/area_forces.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "latdem_fem/fem_model.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/side_by_side.hpp"

using namespace latdem;

TEST(SpringAreaModel, IsTheLinearTriangleFemOnTheSameNodesForAnyNu) {
  // Consistent boundary (K/2 per bordering triangle, masses a third of each
  // triangle): stiffness matrices and masses equal entry by entry.
  const HexLattice lat = test::small_lattice(9, 7);
  for (auto plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
    for (double nu : {-0.3, 0.1, 0.25, 0.45}) {
      Material m = test::paper_material(nu);
      m.plane = plane;
      const LatticeModel dem =
          build_lattice_model(lat, m, {SpringModel::central_area, Kinematics::small, BoundaryTreatment::consistent});
      const auto fem = fem::LinearTriangleModel::setup(lat, m, Kinematics::small);
      const Eigen::MatrixXd Kd = Eigen::MatrixXd(assemble_small_strain_stiffness(dem));
      const Eigen::MatrixXd Kf = Eigen::MatrixXd(fem.assemble_stiffness());
      EXPECT_LT((Kd - Kf).cwiseAbs().maxCoeff(), 1e-12 * Kf.cwiseAbs().maxCoeff()) << "nu = " << nu;
      const auto mass = fem.lumped_mass();
      for (std::size_t n = 0; n < mass.size(); ++n) EXPECT_NEAR(dem.mass[n], mass[n], 1e-14 * mass[n]);
    }
  }
}

TEST(SpringAreaModel, PlateHistoriesMatchFemToRoundOffAtNuOneQuarter) {
  const std::string plate = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml";
  const std::vector<std::string> common = {"material.poisson_ratio=0.25", "lattice.boundary=consistent",
                                           "lattice.subdivisions=63"};
  auto dem_set = common, fem_set = common;
  dem_set.push_back("springs.model=central_area");
  fem_set.push_back("solver=fem");
  const io::BuiltCase dem_case = io::build_case(io::load_case(plate, dem_set));
  Simulation dem(dem_case.setup), fem(io::build_case(io::load_case(plate, fem_set)).setup);
  ASSERT_EQ(dem.dt(), fem.dt());
  const test::SideBySide r = test::run_side_by_side(dem, fem, 20000, 1000);
  EXPECT_GT(r.largest_displacement, 1e-4);
  EXPECT_LT(r.worst_displacement, 1e-10 * r.largest_displacement);
  EXPECT_LT(r.worst_reaction, 1e-10 * r.largest_reaction);
}

TEST(SpringAreaModel, ABrokenSpringRemovesTheAreaTermsOfItsTwoTriangles) {
  const HexLattice lat = test::small_lattice(6, 5);
  const LatticeModel m =
      build_lattice_model(lat, test::paper_material(0.45), {SpringModel::central_area, Kinematics::finite});
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> uni(-1e-4, 1e-4);
  std::vector<Vec2> u(m.node_count());
  for (auto& x : u) x = {uni(gen), uni(gen)};
  // An interior spring: two triangles.
  SpringId e = 0;
  while (lat.spring_triangles[e] != 2) ++e;
  std::vector<std::uint8_t> broken(m.springs.size(), 0);
  broken[e] = 1;
  // Expected: every spring (e as contact only) plus every triangle but e's two.
  double expected = 0.0;
  for (std::size_t k = 0; k < m.springs.size(); ++k) expected += spring_energy(m.springs, m.kinematics, u, k, k == e);
  int skipped = 0;
  for (std::size_t t = 0; t < m.area.size(); ++t) {
    const bool touches = m.area.springs[3 * t] == e || m.area.springs[3 * t + 1] == e || m.area.springs[3 * t + 2] == e;
    skipped += touches;
    if (touches) continue;
    TriangleAreaTerms one;
    one.nodes.assign(m.area.nodes.begin() + 3 * static_cast<std::ptrdiff_t>(t),
                     m.area.nodes.begin() + 3 * static_cast<std::ptrdiff_t>(t) + 3);
    one.springs = {0, 0, 0};
    one.rest_area = {m.area.rest_area[t]};
    one.stiffness = {m.area.stiffness[t]};
    std::vector<Vec2> scratch(u.size());
    expected += add_area_forces(one, m.reference_position, m.kinematics, u, scratch, {}, true);
  }
  EXPECT_EQ(skipped, 2);
  EXPECT_NEAR(lattice_elastic_energy(m, u, broken), expected, 1e-12 * expected);
}

TEST(SpringAreaModel, ASlitLeavesNoAreaTermHoldingThePiecesTogether) {
  // A slit across the strip with the area terms on (nu = 0.45, C > 0): the
  // left half still never feels the right half being pulled away.
  const HexLattice lat = test::small_lattice(20, 7);
  const auto cut = springs_crossing(lat, {0.1025, -0.01}, {0.1025, 0.1});
  LatticeModel m =
      build_lattice_model(lat, test::paper_material(0.45), {SpringModel::central_area, Kinematics::finite});
  SimulationSetup setup{m,
                        {{"left", edge_nodes(lat, LatticeEdge::left), TimeFunction::constant(0.0), std::nullopt},
                         {"right", edge_nodes(lat, LatticeEdge::right), TimeFunction::ramp(0.1, 1.0), std::nullopt}},
                        {},
                        1e-8};
  setup.initially_broken = cut;
  Simulation sim(setup);
  for (int n = 0; n < 2000; ++n) sim.step();
  EXPECT_GT(std::abs(sim.wall_reaction(1).x), 1.0);
  EXPECT_LT(std::abs(sim.wall_reaction(0).x), 1e-12);
  for (NodeId n = 0; n < lat.node_count(); ++n)
    if (lat.position[n].x < 0.1) EXPECT_LT(norm(sim.displacement()[n]), 1e-15) << n;
}

TEST(SpringAreaModel, StabilityBoundStaysAboveTheSpectrum) {
  for (double nu : {0.1, 0.45}) {
    const LatticeModel m =
        build_lattice_model(test::small_lattice(10, 8), test::paper_material(nu), {SpringModel::central_area});
    const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_small_strain_stiffness(m));
    const double inv_m = 1.0 / m.mass[0];
    const double exact =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(inv_m * K, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    const double bound = max_frequency_squared_bound(m);
    EXPECT_GE(bound, exact) << nu;
    EXPECT_LT(bound, 2.0 * exact) << nu;
  }
}
