// The FEM reference against closed forms and against the DEM: a P-wave at
// the continuum speed, a static compression that matches uniaxial stress,
// and, at nu = 1/3, the DEM and FEM being one discrete system (docs/model.md
// section 6) or, with the paper's boundary, agreeing to a measured tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "latdem_fem/fem_model.hpp"
#include "latdem_io/run/run_case.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/cli.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/side_by_side.hpp"

using namespace latdem;

namespace {

const std::string kPlate = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml";

io::BuiltCase plate_case(const std::vector<std::string>& overrides) {
  return io::build_case(io::load_case(kPlate, overrides));
}

}  // namespace

TEST(FemReference, PWaveArrivesAtDistanceOverTheContinuumSpeed) {
  // Strip on rollers (uy = 0 on both long sides): uniaxial strain, c = sqrt(d11 / rho).
  const int nx = 150, rows = 5;
  const HexLattice lat = test::small_lattice(nx, rows);
  for (double nu : {0.2, 0.4}) {
    const Material m = test::paper_material(nu);
    auto fem =
        std::make_shared<const fem::LinearTriangleModel>(fem::LinearTriangleModel::setup(lat, m, Kinematics::small));
    LatticeModel particles;
    particles.reference_position = lat.position;
    particles.mass = fem->lumped_mass();
    for (double mass : particles.mass) particles.inverse_mass.push_back(1.0 / mass);
    const double dt = 0.3 * 2.0 / std::sqrt(fem->max_frequency_squared_bound(particles.mass));
    const double v0 = 0.01;
    Simulation sim(
        SimulationSetup{particles,
                        {{"pusher", edge_nodes(lat, LatticeEdge::left), TimeFunction::ramp(v0, 1.0), std::nullopt},
                         {"bottom", edge_nodes(lat, LatticeEdge::bottom), std::nullopt, TimeFunction::constant(0.0)},
                         {"top", edge_nodes(lat, LatticeEdge::top), std::nullopt, TimeFunction::constant(0.0)}},
                        {},
                        dt,
                        0.0,
                        fem});
    const double c = std::sqrt(elasticity_matrix(m).d11 / m.density);
    const NodeId probe = lat.row_start[rows / 2] + nx / 3;
    const double D = lat.position[probe].x;
    while (sim.time() < 2.5 * D / c) sim.step();
    const double arrival = sim.time() - sim.displacement()[probe].x / v0;
    EXPECT_NEAR(arrival / (D / c), 1.0, 0.02) << "nu = " << nu;
  }
}

TEST(FemReference, DampedStaticCompressionMatchesUniaxialStress) {
  // AB and CD prescribe ux only (CD moved by delta), one particle of AB holds
  // uy: uniaxial stress sigma = E eps. The ends are zig-zag (odd rows end half
  // a spacing in), so the loaded length is taken as H - L/2, their mean.
  const double delta = 0.2e-3, nu = 0.25;
  io::BuiltCase built =
      plate_case({"solver=fem", "material.poisson_ratio=0.25", "walls[0].uy=free", "walls[1].uy=free",
                  "walls[1].ux={ velocity = -1.0, end_displacement = -2.0e-4 }", "time.dt=auto", "time.damping=2.0e4"});
  const Triangulation& lat = built.lattice;
  const HexRows& rows = *built.hex_rows;
  const int mid_row = rows.geometry.rows / 2;
  built.setup.walls.push_back({"hold", {rows.row_start[mid_row]}, std::nullopt, TimeFunction::constant(0.0)});
  Simulation damped(built.setup);
  while (damped.time() < 8e-3) damped.step();

  const double L = rows.geometry.spacing;
  const double H = rows.geometry.length - 0.5 * L;
  const double B = (rows.geometry.rows - 1) * L * std::sqrt(3.0) / 2;
  const double eps = delta / H;
  const double E = 17.1e9, s = 0.010;
  const NodeId e = built.probes[0].node;
  const double y_hold = lat.position[rows.row_start[mid_row]].y;
  RecordProperty("reaction_ratio", std::to_string(damped.wall_reaction(0).x / (-E * eps * B * s)));
  RecordProperty("uE_ratio", std::to_string(damped.displacement()[e].x / (-0.5 * delta)));
  RecordProperty("qE_ratio", std::to_string(damped.displacement()[e].y / (nu * eps * (lat.position[e].y - y_hold))));
  EXPECT_NEAR(damped.wall_reaction(0).x / (-E * eps * B * s), 1.0, 5e-3);
  EXPECT_NEAR(damped.displacement()[e].x / (-0.5 * delta), 1.0, 5e-3);
  EXPECT_NEAR(damped.displacement()[e].y / (nu * eps * (lat.position[e].y - y_hold)), 1.0, 5e-3);
  EXPECT_LT(damped.kinetic_energy(), 1e-9 * damped.elastic_energy());  // at rest
}

TEST(FemReference, DemWithConsistentBoundaryAndFemAreOneSystemAtOneThird) {
  // Same nodes, same masses, same stiffness matrix: the histories agree to round-off.
  const std::vector<std::string> common = {"material.poisson_ratio=0.3333333333333333", "lattice.boundary=consistent",
                                           "lattice.subdivisions=63"};
  auto dem_overrides = common, fem_overrides = common;
  fem_overrides.push_back("solver=fem");
  const io::BuiltCase dem_case = plate_case(dem_overrides);
  Simulation dem(dem_case.setup);
  Simulation fem(plate_case(fem_overrides).setup);
  ASSERT_EQ(dem.dt(), fem.dt());
  const test::SideBySide r = test::run_side_by_side(dem, fem, 20000, 500);
  EXPECT_GT(r.largest_displacement, 1e-4);
  RecordProperty("worst_relative", std::to_string(r.worst_displacement / r.largest_displacement));
  EXPECT_LT(r.worst_displacement, 1e-10 * r.largest_displacement);
  EXPECT_LT(r.worst_reaction, 1e-10 * r.largest_reaction);
}

TEST(FemReference, TriangleSpringsAndFemAreOneSystemAtAnyPoissonRatio) {
  // triangle_springs carries each linear triangle's energy in its edges: on
  // the FEM's own nodes, with the consistent masses, it is the FEM for every
  // nu, not only at 1/3 (small kinematics, the case's dt for both).
  for (const char* nu : {"0.1", "0.45"}) {
    const std::vector<std::string> common = {std::string("material.poisson_ratio=") + nu, "lattice.boundary=consistent",
                                             "lattice.subdivisions=63", "time.steps=6000"};
    auto dem_overrides = common, fem_overrides = common;
    dem_overrides.push_back("springs.model=triangle_springs");
    fem_overrides.push_back("solver=fem");
    const io::BuiltCase dem_case = plate_case(dem_overrides);
    Simulation dem(dem_case.setup);
    Simulation fem(plate_case(fem_overrides).setup);
    ASSERT_EQ(dem.dt(), fem.dt());
    const test::SideBySide r = test::run_side_by_side(dem, fem, 6000, 500);
    EXPECT_GT(r.largest_displacement, 1e-4);
    EXPECT_LT(r.worst_displacement, 1e-10 * r.largest_displacement) << "nu = " << nu;
  }
}

TEST(FemReference, PapersDemAgreesWithFemAtNuOneThirdToTheMeasuredTolerance) {
  // The Section 4 plate as the paper ran it (nu = 0.33, uniform masses, full
  // edge springs) against FEM. Measured: <u_E> 0.005 %, <q_E> 1.0 %, R_AB at
  // 2 ms 0.8 %, <R_AB> 2.5 %. The 1 % in q_E is the lattice's own Poisson's
  // ratio, 1/3 against the material's 0.33 (q scales with nu: 0.3333/0.33 =
  // 1.010); the 2.5 % in the mean reaction is the paper boundary's extra
  // edge springs (37 rows acting as 37, not 36, row spacings high).
  latdem::test::TempDir tmp("dem-fem");
  nlohmann::json results[2];
  for (int k = 0; k < 2; ++k) {
    io::CaseSpec spec = io::load_case(kPlate, k == 0 ? std::vector<std::string>{"output.vtu=false"}
                                                     : std::vector<std::string>{"output.vtu=false", "solver=fem"});
    spec.output_dir = tmp.path() / (k == 0 ? "dem" : "fem");
    io::prepare_output_dir(spec.output_dir);
    results[k] = io::run_case(spec, io::build_case(spec));
  }
  const auto rel = [&](const nlohmann::json::json_pointer& p) {
    return std::abs(results[0][p].get<double>() / results[1][p].get<double>() - 1.0);
  };
  for (const char* p : {"/probes/E/time_average/ux", "/probes/E/time_average/uy", "/walls/AB/final_reaction/Rx",
                        "/walls/AB/time_average_reaction/Rx"}) {
    RecordProperty(p, std::to_string(rel(nlohmann::json::json_pointer(p))));
  }
  EXPECT_LT(rel("/probes/E/time_average/ux"_json_pointer), 1e-3);
  EXPECT_LT(rel("/probes/E/time_average/uy"_json_pointer), 1.5e-2);
  EXPECT_LT(rel("/walls/AB/final_reaction/Rx"_json_pointer), 1.5e-2);
  EXPECT_LT(rel("/walls/AB/time_average_reaction/Rx"_json_pointer), 3e-2);
}
